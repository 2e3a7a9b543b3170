# The Python module `workcell` (docs/python.md): one extension over the libraries, installed into
# WORKCELL_PYTHON_INSTALL_DIR under the prefix.
# Debian's layout, on the interpreter's sys.path for the prefixes /usr and /usr/local; another
# prefix goes in PYTHONPATH.
set(WORKCELL_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
  CACHE STRING "Where cmake --install puts the Python module, relative to the prefix")

pybind11_add_module(workcell_python MODULE workcell_module.cpp)
set_target_properties(workcell_python PROPERTIES OUTPUT_NAME workcell)
# The data directory from the installed module's folder: the same prefix's share/workcell.
file(RELATIVE_PATH data_from_module /prefix/${WORKCELL_PYTHON_INSTALL_DIR} /prefix/${WORKCELL_DATA_DIR})
target_compile_definitions(workcell_python PRIVATE WORKCELL_PYTHON_DATA_DIR="${data_from_module}")
target_link_libraries(workcell_python PRIVATE workcell_options workcell_sim workcell_design workcell_robot
  workcell_vision fmt::fmt)
# In the build tree, the source tree's data, named beside the module as beside the executables.
file(GENERATE OUTPUT $<TARGET_FILE_DIR:workcell_python>/workcell-data-dir.txt CONTENT "${PROJECT_SOURCE_DIR}\n")
install(TARGETS workcell_python LIBRARY DESTINATION ${WORKCELL_PYTHON_INSTALL_DIR})
