workcell_module(placement SOURCES placement.cpp DEPENDS workcell_control workcell_config fmt::fmt)
