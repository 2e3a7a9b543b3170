# Writes the program's version and git commit into one generated source (build_info.cpp.in), run at
# every build: configure_file rewrites it only when they change, so a new commit recompiles that one
# object and relinks, and ccache keeps everything else.
# Usage: cmake -DSOURCE_DIR=... -DVERSION=... -DINPUT=... -DOUTPUT=... -P BuildInfo.cmake
set(WORKCELL_COMMIT unknown)
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} rev-parse HEAD
                  OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE failed ERROR_QUIET)
  if(NOT failed AND commit)
    set(WORKCELL_COMMIT ${commit})
    # Tracked files changed since that commit: the binary is not that commit's.
    execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} status --porcelain --untracked-files=no
                    OUTPUT_VARIABLE changes RESULT_VARIABLE failed ERROR_QUIET)
    if(NOT failed AND changes)
      string(APPEND WORKCELL_COMMIT "-dirty")
    endif()
  endif()
endif()
set(WORKCELL_VERSION ${VERSION})
configure_file(${INPUT} ${OUTPUT} @ONLY)
