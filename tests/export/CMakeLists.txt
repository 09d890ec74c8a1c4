# Tests of vepro_export: the stream CSV, G-code and its fitter, plots and their PNGs, the viewer page, the size
# table and the progress bar; the viewer in a headless browser.
add_executable(vepro_export_tests plot_test.cpp viewer_test.cpp gcode_test.cpp gcode_fit_test.cpp post_test.cpp table_progress_test.cpp)
target_link_libraries(vepro_export_tests PRIVATE vepro_export PkgConfig::CAIRO nlohmann_json::nlohmann_json GTest::gtest_main)  # cairo decodes the plots' PNGs
gtest_discover_tests(vepro_export_tests DISCOVERY_TIMEOUT 60)

# `vepro view` in headless Chromium (Debian chromium, driven by puppeteer-core from scripts/fetch-web.sh): the path
# where its bounding box projects, the slider moving the tool marker, no error logged; fails naming the setup or
# fetch script when chromium or the npm packages are missing. Two browser sessions and a 2 M-setpoint page: about
# 40 s on the loaded machine, slow (the ASan run covers `vepro view` through the CLI tests).
add_test(NAME cases.view_browser
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/view_browser.sh $<TARGET_FILE:vepro> ${VEPRO_WEB_DIR} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/view_browser)
set_tests_properties(cases.view_browser PROPERTIES LABELS slow TIMEOUT 300 RESOURCE_LOCK chromium)

# GRBL 1.1 programs read by the npm G-code parser gcode-parser (scripts/fetch-web.sh installs it into VEPRO_WEB_DIR):
# every word one GRBL accepts, tool changes as pauses with the spindle stopped.
find_program(NODE node)
if(NODE)
  add_test(NAME export.grbl_parser
           COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/grbl_parser_test.mjs $<TARGET_FILE:vepro> ${VEPRO_WEB_DIR} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/grbl_parser)
  set_tests_properties(export.grbl_parser PROPERTIES TIMEOUT 120)
endif()
