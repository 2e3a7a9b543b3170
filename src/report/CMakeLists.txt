# The charting library of the interactive plots: uPlot's minified script and style sheet, from web/
# (scripts/setup runs npm ci there), read into a generated source so that every page opens offline.
set(charting_dir ${PROJECT_SOURCE_DIR}/web/node_modules/uplot/dist)
set(charting_sources "")
foreach(asset js css)
  set(file ${charting_dir}/uPlot.iife.min.js)
  if(asset STREQUAL css)
    set(file ${charting_dir}/uPlot.min.css)
  endif()
  if(NOT EXISTS ${file})
    message(FATAL_ERROR "${file} is missing: run scripts/setup, which runs npm ci in web/")
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  file(READ ${file} hex HEX)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," bytes "${hex}")
  set(charting_${asset} "${bytes}")
endforeach()
configure_file(charting_library.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/charting_library.cpp @ONLY)

workcell_module(report SOURCES plot.cpp html.cpp run_report.cpp line_report.cpp ${CMAKE_CURRENT_BINARY_DIR}/charting_library.cpp
  DEPENDS workcell_sim workcell_line nlohmann_json::nlohmann_json fmt::fmt)
target_include_directories(workcell_report PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
