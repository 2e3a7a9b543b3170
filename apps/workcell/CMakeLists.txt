add_executable(workcell
  main.cpp
  simulate_command.cpp
  robot_command.cpp
  vision_command.cpp
  design_command.cpp
  tune_command.cpp
  experiment_command.cpp
  run_command.cpp
  run_outputs.cpp
  cell_command.cpp
  child_process.cpp
  options.cpp
)
target_compile_definitions(workcell PRIVATE WORKCELL_VERSION="${PROJECT_VERSION}")
target_link_libraries(workcell PRIVATE workcell_options workcell_sim workcell_report workcell_robot workcell_vision workcell_design workcell_tuning workcell_experiment workcell_remote workcell_placement
  CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
