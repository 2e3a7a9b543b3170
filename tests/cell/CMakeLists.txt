workcell_test(cell_tests SOURCES conveyor_test.cpp drift_test.cpp DEPENDS workcell_cell)
