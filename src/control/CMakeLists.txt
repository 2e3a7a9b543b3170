workcell_module(control
  SOURCES reason.cpp belt_estimator.cpp command_streamer.cpp vision_task.cpp cycle_task.cpp feedback_task.cpp drift_task.cpp controller.cpp
  DEPENDS workcell_planning workcell_plant workcell_feedback workcell_robot workcell_config fmt::fmt)
