# Two processes each paced in real time: run alone, so that a loaded machine does not starve them.
add_executable(remote_tests cell_link_test.cpp)
target_link_libraries(remote_tests PRIVATE workcell_options workcell_test_support nlohmann_json::nlohmann_json
  GTest::gtest_main)
add_dependencies(remote_tests workcell)
# Labelled realtime: scripts/test gives each of them up to three tries.
gtest_discover_tests(remote_tests DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE TIMEOUT 120 LABELS realtime)
workcell_test(remote_port_tests SOURCES cell_link_ports_test.cpp DEPENDS workcell_remote)
# Its own binary: it replaces operator new and delete to count allocations.
workcell_test(realtime_allocation_tests SOURCES realtime_allocation_test.cpp
  DEPENDS workcell_remote workcell_runtime workcell_link workcell_allocation_counter)
