workcell_module(config SOURCES reader.cpp data_directory.cpp DEPENDS fmt::fmt tomlplusplus::tomlplusplus)
