workcell_test(runtime_tests SOURCES transports_test.cpp statistics_test.cpp periodic_thread_test.cpp runtime_test.cpp
  DEPENDS workcell_runtime)
