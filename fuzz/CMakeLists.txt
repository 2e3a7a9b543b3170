# The link decoder's fuzzer and the generator of its seed corpus, and the fuzzers of the scenario,
# cell, robot and line readers and of the image decoders (scripts/fuzz). The link's two are built from
# the codec's own sources rather than workcell_link: only the codec is instrumented, and neither
# needs the modules below link (the codec uses their headers only).
find_package(ZLIB REQUIRED)
set(link_codec ${PROJECT_SOURCE_DIR}/src/link/wire.cpp ${PROJECT_SOURCE_DIR}/src/link/messages.cpp)

add_executable(link_fuzz_corpus link_fuzz_corpus.cpp ${link_codec})
target_include_directories(link_fuzz_corpus PRIVATE ${PROJECT_SOURCE_DIR}/tests/link)
target_link_libraries(link_fuzz_corpus PRIVATE workcell_options workcell_geometry ZLIB::ZLIB fmt::fmt)

if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_executable(link_decode_fuzz link_decode_fuzz.cpp ${link_codec})
  target_compile_options(link_decode_fuzz PRIVATE ${fuzz_flags})
  target_link_options(link_decode_fuzz PRIVATE ${fuzz_flags})
  target_link_libraries(link_decode_fuzz PRIVATE workcell_options workcell_geometry ZLIB::ZLIB fmt::fmt)
  # The readers' and decoders' fuzzers: the modules they use are instrumented with them (the
  # top-level CMakeLists.txt compiles everything with -fsanitize=fuzzer-no-link when WORKCELL_FUZZ is on).
  foreach(reader scenario cell robot image line)
    add_executable(${reader}_fuzz ${reader}_fuzz.cpp)
    target_compile_definitions(${reader}_fuzz PRIVATE WORKCELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_compile_options(${reader}_fuzz PRIVATE ${fuzz_flags})
    target_link_options(${reader}_fuzz PRIVATE ${fuzz_flags})
  endforeach()
  target_link_libraries(scenario_fuzz PRIVATE workcell_options workcell_sim)
  target_link_libraries(cell_fuzz PRIVATE workcell_options workcell_design)
  target_link_libraries(robot_fuzz PRIVATE workcell_options workcell_robot)
  target_link_libraries(image_fuzz PRIVATE workcell_options workcell_vision)
  target_link_libraries(line_fuzz PRIVATE workcell_options workcell_line)
else()
  message(STATUS "the fuzzers need clang's libFuzzer: configure with CMAKE_CXX_COMPILER=clang++ (scripts/fuzz)")
endif()
