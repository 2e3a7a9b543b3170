# workcell_bench(NAME SOURCES... DEPENDS libs...): a Google Benchmark executable.
function(workcell_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE workcell_options ${ARG_DEPENDS} benchmark::benchmark)
endfunction()

workcell_bench(bench_cycle SOURCES cycle_bench.cpp DEPENDS workcell_sim)
workcell_bench(bench_robot SOURCES robot_bench.cpp DEPENDS workcell_robot orocos-kdl)
workcell_bench(bench_vision SOURCES vision_bench.cpp DEPENDS workcell_vision ${OpenCV_LIBS})
target_compile_definitions(bench_cycle PRIVATE WORKCELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
workcell_bench(bench_path SOURCES path_bench.cpp DEPENDS workcell_planning)
workcell_bench(bench_runtime SOURCES runtime_bench.cpp DEPENDS workcell_runtime)
# Its peer process is the tests' (tests/dds).
if(WORKCELL_TESTS)
  workcell_bench(bench_dds SOURCES dds_bench.cpp DEPENDS workcell_dds_peer)
endif()
workcell_bench(bench_line SOURCES line_bench.cpp DEPENDS workcell_line)
target_compile_definitions(bench_line PRIVATE WORKCELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
