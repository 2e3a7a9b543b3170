# Every shipped scenario's summary and trace, and the thesis experiments' results, byte for byte.
add_test(NAME golden_results COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check $<TARGET_FILE:workcell>)
