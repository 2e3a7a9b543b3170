cmake_minimum_required(VERSION 3.25)
project(workcell VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(WORKCELL_WERROR "Treat compiler warnings as errors" OFF)
option(WORKCELL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WORKCELL_TESTS "Build the tests (GoogleTest; KDL and OpenCV as oracles)" ON)
option(WORKCELL_BENCHMARKS "Build the benchmarks (Google Benchmark; KDL and OpenCV as peers)" ON)
# The Python module (python/, docs/python.md): on by default when pybind11 and Python's headers are
# found; given as OFF, neither is looked for.
if(NOT DEFINED WORKCELL_PYTHON)
  find_package(Python3 3.9 QUIET COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG QUIET)
  set(python_found OFF)
  if(Python3_FOUND AND pybind11_FOUND)
    set(python_found ON)
  endif()
endif()
option(WORKCELL_PYTHON "Build the Python module (pybind11)" ${python_found})
option(WORKCELL_FUZZ "Build the fuzzers of the link decoder and the scenario reader (clang only) (scripts/fuzz)" OFF)

include(cmake/Warnings.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# SHA-256 of the scenario in run.json (libcrypto's EVP).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# What only the tests and benchmarks use: the program and the libraries build without any of it.
if(WORKCELL_TESTS)
  find_package(GTest REQUIRED)
endif()
if(WORKCELL_TESTS OR WORKCELL_BENCHMARKS)
  find_package(orocos_kdl REQUIRED)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
endif()
if(WORKCELL_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
if(WORKCELL_PYTHON)
  find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG REQUIRED)
endif()
# Where the data (robots, parts) is installed, relative to the prefix; bin/workcell and the Python
# module look for it there (include/workcell/config/data_directory.hpp, python/).
set(WORKCELL_DATA_DIR share/workcell)

# A fuzzing build instruments every module for libFuzzer's coverage, with ASan and UBSan
# (fuzz/CMakeLists.txt, scripts/fuzz).
if(WORKCELL_FUZZ AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# One library per module; each depends only on modules listed before it (docs/architecture.md).
add_subdirectory(src)
add_subdirectory(apps/workcell)
if(WORKCELL_PYTHON)
  add_subdirectory(python)
endif()

if(WORKCELL_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WORKCELL_BENCHMARKS)
  add_subdirectory(bench)
endif()

include(cmake/Install.cmake)

# In the build tree: every executable has a file beside it naming this source tree, its last resort.
function(workcell_mark_build_tree directory)
  get_property(targets DIRECTORY ${directory} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    # One file per folder: executables of one folder share it.
    if(type STREQUAL "EXECUTABLE")
      file(GENERATE OUTPUT $<TARGET_FILE_DIR:${target}>/workcell-data-dir.txt CONTENT "${PROJECT_SOURCE_DIR}\n")
      break()
    endif()
  endforeach()
  get_property(subdirectories DIRECTORY ${directory} PROPERTY SUBDIRECTORIES)
  foreach(subdirectory IN LISTS subdirectories)
    workcell_mark_build_tree(${subdirectory})
  endforeach()
endfunction()
workcell_mark_build_tree(${PROJECT_SOURCE_DIR})

if(WORKCELL_FUZZ)
  add_subdirectory(fuzz)
endif()
