workcell_test(vision_tests
  SOURCES
    image_test.cpp
    parts_test.cpp
    blobs_test.cpp
    render_test.cpp
    accuracy_test.cpp
    refusal_test.cpp
    station_test.cpp
    settings_test.cpp
    critical_points_test.cpp
    drift_test.cpp
  DEPENDS workcell_vision ${OpenCV_LIBS})
workcell_test(vision_cli_tests SOURCES cli_test.cpp DEPENDS workcell_test_support nlohmann_json::nlohmann_json)
add_dependencies(vision_cli_tests workcell)
