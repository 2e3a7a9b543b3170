workcell_test(design_tests SOURCES intercept_test.cpp cell_test.cpp analysis_test.cpp validation_test.cpp
  DEPENDS workcell_design workcell_line)
# The command as a user runs it: needs the whole CLI.
workcell_test(design_cli_tests SOURCES design_cli_test.cpp DEPENDS workcell_test_support nlohmann_json::nlohmann_json)
add_dependencies(design_cli_tests workcell)
