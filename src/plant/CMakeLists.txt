workcell_module(plant SOURCES ports.cpp motion_controller.cpp puma_arm.cpp arm_factory.cpp
  DEPENDS workcell_robot workcell_vision workcell_geometry fmt::fmt)
