workcell_module(cell SOURCES conveyor.cpp drift.cpp DEPENDS workcell_geometry)
