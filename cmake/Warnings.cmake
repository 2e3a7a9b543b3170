# Project-wide compile options, applied to every target through the workcell_options interface.
add_library(workcell_options INTERFACE)
target_compile_options(workcell_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
if(WORKCELL_WERROR)
  target_compile_options(workcell_options INTERFACE -Werror)
endif()
if(WORKCELL_SANITIZE)
  # GCC's -Wmaybe-uninitialized misfires on ASan-instrumented code (std::optional<std::string> moves).
  target_compile_options(workcell_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=all -Wno-maybe-uninitialized)
  target_link_options(workcell_options INTERFACE -fsanitize=address,undefined)
endif()

# workcell_library(TARGET NAME): TARGET is installed and exported as workcell::NAME (cmake/Install.cmake),
# under the same name in this build, and listed in link order for workcell.pc.
function(workcell_library target name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  add_library(workcell::${name} ALIAS ${target})
  set_property(GLOBAL APPEND PROPERTY WORKCELL_LIBRARIES ${target})
endfunction()

# workcell_module(NAME [SOURCES...] DEPENDS libs...) defines the library workcell_NAME (header-only
# without sources) from src/NAME, with the public headers in include/workcell/NAME. The warning
# options stay in this build: a consumer of the installed library compiles with its own.
function(workcell_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  set(scope PUBLIC)
  if(ARG_SOURCES)
    add_library(workcell_${name} STATIC ${ARG_SOURCES})
  else()
    add_library(workcell_${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  target_include_directories(workcell_${name} ${scope} $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
  target_link_libraries(workcell_${name} ${scope} $<BUILD_INTERFACE:workcell_options> ${ARG_DEPENDS})
  target_compile_features(workcell_${name} ${scope} cxx_std_20)  # the headers' language, for consumers
  # The Python module is a shared object: the static libraries linked into it must be PIC.
  if(WORKCELL_PYTHON AND ARG_SOURCES)
    set_target_properties(workcell_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
  workcell_library(workcell_${name} ${name})
endfunction()

# workcell_test(NAME SOURCES... DEPENDS libs...) defines a GoogleTest executable registered with CTest.
function(workcell_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE workcell_options ${ARG_DEPENDS} workcell_test_paths GTest::gtest_main
    GTest::gmock)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()
