# cmake --install: the CLI, the public headers, the module libraries with a CMake package
# (find_package(workcell), targets workcell::<module>) and workcell.pc, and the data directory.
# Every path is relative to the prefix given at install time (docs/architecture.md, "Installed").
include(CMakePackageConfigHelpers)

# WORKCELL_DATA_DIR (CMakeLists.txt) is fixed, not GNUInstallDirs': bin/workcell looks for its data
# in ../share/workcell (include/workcell/config/data_directory.hpp).
set(config_dir lib/cmake/workcell)

install(TARGETS workcell RUNTIME DESTINATION bin)
install(DIRECTORY robots data scenarios cells placement DESTINATION ${WORKCELL_DATA_DIR})
install(FILES LICENSE DESTINATION share/doc/workcell)
install(DIRECTORY include/workcell DESTINATION include)

get_property(libraries GLOBAL PROPERTY WORKCELL_LIBRARIES)
install(TARGETS ${libraries} EXPORT workcellTargets ARCHIVE DESTINATION lib INCLUDES DESTINATION include)
install(EXPORT workcellTargets NAMESPACE workcell:: DESTINATION ${config_dir})
configure_package_config_file(cmake/workcellConfig.cmake.in ${PROJECT_BINARY_DIR}/workcellConfig.cmake
  INSTALL_DESTINATION ${config_dir} PATH_VARS WORKCELL_DATA_DIR)
# 0.x: a minor version may break the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/workcellConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/workcellConfig.cmake ${PROJECT_BINARY_DIR}/workcellConfigVersion.cmake
  DESTINATION ${config_dir})

# workcell.pc names the static libraries dependents first (each module uses only those registered
# before it, src/CMakeLists.txt).
set(WORKCELL_PC_LIBS "")
list(REVERSE libraries)
foreach(library IN LISTS libraries)
  get_target_property(type ${library} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    string(APPEND WORKCELL_PC_LIBS " -l${library}")
  endif()
endforeach()
configure_file(cmake/workcell.pc.in ${PROJECT_BINARY_DIR}/workcell.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/workcell.pc DESTINATION lib/pkgconfig)
