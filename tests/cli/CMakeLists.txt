workcell_test(cli_tests SOURCES simulate_cli_test.cpp run_cli_test.cpp DEPENDS workcell_test_support nlohmann_json::nlohmann_json)
add_dependencies(cli_tests workcell)
