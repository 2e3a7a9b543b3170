workcell_test(robot_tests
  SOURCES
    kdl_oracle.cpp
    kinematics_test.cpp
    inverse_kinematics_test.cpp
    dynamics_test.cpp
    counters_test.cpp
    differentiation_test.cpp
    model_file_test.cpp
  DEPENDS workcell_robot orocos-kdl)
workcell_test(robot_cli_tests SOURCES cli_test.cpp DEPENDS workcell_robot workcell_test_support nlohmann_json::nlohmann_json)
add_dependencies(robot_cli_tests workcell)
