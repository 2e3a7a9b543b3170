# The peer process of the two-process tests and of bench_dds (dds_peer.cpp).
add_executable(dds_peer dds_peer.cpp)
target_link_libraries(dds_peer PRIVATE workcell_options workcell_dds workcell_runtime CLI11::CLI11)
# What runs the peer needs: peer_process.hpp, the peer's path, and the peer built first.
add_library(workcell_dds_peer INTERFACE)
target_include_directories(workcell_dds_peer INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(workcell_dds_peer INTERFACE WORKCELL_DDS_PEER="$<TARGET_FILE:dds_peer>")
target_link_libraries(workcell_dds_peer INTERFACE workcell_dds workcell_runtime)
add_dependencies(workcell_dds_peer dds_peer)

workcell_test(dds_tests SOURCES messages_test.cpp transport_test.cpp two_process_test.cpp confinement_test.cpp
  DEPENDS workcell_dds_peer)
