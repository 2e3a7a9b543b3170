workcell_module(line SOURCES stream.cpp object_queue.cpp allocation.cpp line_scenario.cpp line_simulation.cpp output.cpp
  DEPENDS workcell_config workcell_cell workcell_vision workcell_control workcell_sim nlohmann_json::nlohmann_json fmt::fmt)
