workcell_test(cli_tests SOURCES command_line_test.cpp simulate_cli_test.cpp run_cli_test.cpp run_record_test.cpp
  exit_status_test.cpp docs_coverage_test.cpp DEPENDS workcell_test_support nlohmann_json::nlohmann_json
  tomlplusplus::tomlplusplus)
add_dependencies(cli_tests workcell)
