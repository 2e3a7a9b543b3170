workcell_module(vision
  SOURCES
    camera.cpp
    parts.cpp
    image.cpp
    render.cpp
    blobs.cpp
    orientation.cpp
    analysis.cpp
    station.cpp
    settings.cpp
    critical_points.cpp
    wrist_camera.cpp
    drift.cpp
  DEPENDS workcell_config workcell_geometry Eigen3::Eigen fmt::fmt tomlplusplus::tomlplusplus
    opencv_imgcodecs opencv_core)
