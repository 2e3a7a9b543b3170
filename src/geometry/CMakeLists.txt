workcell_module(geometry DEPENDS Eigen3::Eigen)
