# PNG input (image.cpp) through libpng alone: OpenCV's codecs loaded GDAL and its kin into the program.
find_package(PNG REQUIRED)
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
    answers.cpp
  DEPENDS workcell_config workcell_geometry Eigen3::Eigen fmt::fmt tomlplusplus::tomlplusplus
    PNG::PNG nlohmann_json::nlohmann_json)
# The vision code reads no errno after a math function: without it, each of the fit's square roots
# is one instruction instead of one and a test for a negative argument (the results are the same).
target_compile_options(workcell_vision PRIVATE -fno-math-errno)
