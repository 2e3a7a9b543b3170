find_package(ZLIB REQUIRED)
workcell_module(link SOURCES messages.cpp wire.cpp sequence.cpp udp.cpp session.cpp
  DEPENDS workcell_plant workcell_vision workcell_geometry fmt::fmt ZLIB::ZLIB)
