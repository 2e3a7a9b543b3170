workcell_module(remote SOURCES cell_link.cpp emulator.cpp remote_controller.cpp
  DEPENDS workcell_sim workcell_link workcell_runtime workcell_control fmt::fmt)
