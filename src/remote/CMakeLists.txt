workcell_module(remote SOURCES cell_link.cpp emulator.cpp task_host.cpp feedback_host.cpp vision_host.cpp
  remote_controller.cpp
  DEPENDS workcell_sim workcell_link workcell_dds workcell_runtime workcell_control fmt::fmt)
