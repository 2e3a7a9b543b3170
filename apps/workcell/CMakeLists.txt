# The version and commit, refreshed at every build in one generated source (cmake/BuildInfo.cmake).
set(build_info ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(workcell_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/build_info.cpp.in -DOUTPUT=${build_info}
          -P ${PROJECT_SOURCE_DIR}/cmake/BuildInfo.cmake
  BYPRODUCTS ${build_info}
  COMMENT "Reading the source tree's git commit")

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
  run_record.cpp
  exit_status.cpp
  cell_command.cpp
  child_process.cpp
  options.cpp
  ${build_info}
)
add_dependencies(workcell workcell_build_info)
target_include_directories(workcell PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(workcell PRIVATE workcell_options workcell_sim workcell_line workcell_report workcell_robot workcell_vision workcell_design workcell_tuning workcell_experiment workcell_remote workcell_placement
  CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json OpenSSL::Crypto)
