workcell_test(control_tests
  SOURCES belt_estimator_test.cpp command_streamer_test.cpp channel_test.cpp cycle_task_test.cpp feedback_task_test.cpp controller_test.cpp
    drift_task_test.cpp
  DEPENDS workcell_control workcell_cell)
# Its own binary: it replaces the global operator new/delete to count allocations on the periodic path.
workcell_test(control_allocation_tests SOURCES allocation_test.cpp DEPENDS workcell_control workcell_sim workcell_allocation_counter)
