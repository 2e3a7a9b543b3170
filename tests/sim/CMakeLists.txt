workcell_test(sim_tests SOURCES scenario_test.cpp simulation_test.cpp puma_cell_test.cpp executive_test.cpp
              drift_correction_test.cpp run_size_test.cpp belt_reversal_test.cpp named_files_test.cpp property_test.cpp
              DEPENDS workcell_sim workcell_line)
