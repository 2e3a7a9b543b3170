workcell_module(robot
  SOURCES
    model.cpp
    model_file.cpp
    chain.cpp
    kinematics.cpp
    inverse_kinematics.cpp
    dynamics.cpp
    counters.cpp
    differentiation.cpp
    counter_torques.cpp
    answers.cpp
  DEPENDS workcell_config workcell_geometry Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json)
