# Every HTML report rendered in headless Chromium (Debian's chromium, puppeteer-core from web/).
add_test(NAME report_pages COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check-pages $<TARGET_FILE:workcell>
  ${CMAKE_CURRENT_BINARY_DIR}/screenshots)
set_tests_properties(report_pages PROPERTIES TIMEOUT 1200)

workcell_test(report_tests SOURCES line_report_test.cpp DEPENDS workcell_report workcell_line)
