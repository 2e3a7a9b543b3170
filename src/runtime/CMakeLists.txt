find_package(Threads REQUIRED)
workcell_module(runtime SOURCES clock.cpp realtime.cpp statistics.cpp periodic_thread.cpp runtime.cpp
  DEPENDS workcell_control nlohmann_json::nlohmann_json fmt::fmt Threads::Threads)
