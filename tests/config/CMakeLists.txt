workcell_test(config_tests SOURCES reader_test.cpp DEPENDS workcell_config)
# Its CLI test runs the built workcell binary.
workcell_test(data_directory_tests SOURCES data_directory_test.cpp DEPENDS workcell_config workcell_test_support)
