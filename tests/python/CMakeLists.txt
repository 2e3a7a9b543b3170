# The Python module's tests (unittest), against the module and the CLI of this build.
add_test(NAME python_module
  COMMAND ${Python3_EXECUTABLE} -m unittest -v test_workcell
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_module PROPERTIES ENVIRONMENT
  "PYTHONPATH=$<TARGET_FILE_DIR:workcell_python>;WORKCELL_CLI=$<TARGET_FILE:workcell>;WORKCELL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
