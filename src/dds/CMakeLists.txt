# Cyclone DDS (its C API, ddsc) as the transport of controller channels between processes
# (docs/dds.md). GLOBAL: CycloneDDS::ddsc is named by every target that links workcell_dds.
find_package(CycloneDDS 0.10 REQUIRED GLOBAL)

# The message types: idlc compiles the IDL into C (compound literals, so it cannot be built as
# C++), built here as C in a library of its own, without the project's warning flags.
enable_language(C)
idlc_generate(TARGET workcell_dds_idl FILES workcell_messages.idl)
add_library(workcell_dds_messages STATIC ${CMAKE_CURRENT_BINARY_DIR}/workcell_messages.c)
target_include_directories(workcell_dds_messages SYSTEM PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
target_link_libraries(workcell_dds_messages PUBLIC CycloneDDS::ddsc)
workcell_library(workcell_dds_messages dds_messages)
# Installed beside dds/messages.hpp, which includes it by a quoted name.
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/workcell_messages.h DESTINATION include/workcell/dds)

workcell_module(dds SOURCES participant.cpp qos.cpp messages.cpp endpoint.cpp
  DEPENDS workcell_control workcell_dds_messages fmt::fmt)
