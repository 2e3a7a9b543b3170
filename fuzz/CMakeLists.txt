# The link decoder's fuzzer and the generator of its seed corpus, and the scenario reader's fuzzer
# (scripts/fuzz). Both are built from
# the codec's own sources rather than workcell_link: only the codec is instrumented, and neither
# needs the modules below link (the codec uses their headers only).
find_package(ZLIB REQUIRED)
set(link_codec ${PROJECT_SOURCE_DIR}/src/link/wire.cpp ${PROJECT_SOURCE_DIR}/src/link/messages.cpp)

add_executable(link_fuzz_corpus link_fuzz_corpus.cpp ${link_codec})
target_include_directories(link_fuzz_corpus PRIVATE ${PROJECT_SOURCE_DIR}/tests/link)
target_link_libraries(link_fuzz_corpus PRIVATE workcell_options workcell_geometry ZLIB::ZLIB)

if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_executable(link_decode_fuzz link_decode_fuzz.cpp ${link_codec})
  target_compile_options(link_decode_fuzz PRIVATE ${fuzz_flags})
  target_link_options(link_decode_fuzz PRIVATE ${fuzz_flags})
  target_link_libraries(link_decode_fuzz PRIVATE workcell_options workcell_geometry ZLIB::ZLIB)
  # The scenario reader's fuzzer: the modules it uses are instrumented with it (the top-level
  # CMakeLists.txt compiles everything with -fsanitize=fuzzer-no-link when WORKCELL_FUZZ is on).
  add_executable(scenario_fuzz scenario_fuzz.cpp)
  target_compile_definitions(scenario_fuzz PRIVATE WORKCELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(scenario_fuzz PRIVATE ${fuzz_flags})
  target_link_options(scenario_fuzz PRIVATE ${fuzz_flags})
  target_link_libraries(scenario_fuzz PRIVATE workcell_options workcell_sim)
else()
  message(STATUS "link_decode_fuzz and scenario_fuzz need clang's libFuzzer: configure with "
                 "CMAKE_CXX_COMPILER=clang++ (scripts/fuzz)")
endif()
