workcell_test(line_tests SOURCES stream_test.cpp object_queue_test.cpp allocation_test.cpp line_scenario_test.cpp
              line_simulation_test.cpp design_rate_test.cpp DEPENDS workcell_line workcell_design)
