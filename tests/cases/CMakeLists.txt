# Tests of vepro_cases: SVG path parsing and import, the case generators, plots, PNG, size table, progress bar.
add_executable(vepro_cases_tests
  svg_path_test.cpp svg_import_test.cpp cases_test.cpp plot_test.cpp table_progress_test.cpp cli_test.cpp)
target_link_libraries(vepro_cases_tests PRIVATE vepro_cases GTest::gtest_main)
target_compile_definitions(vepro_cases_tests PRIVATE
  VEPRO_CASES_DRAWINGS="${PROJECT_SOURCE_DIR}/examples/cases"
  VEPRO_EXECUTABLE="$<TARGET_FILE:vepro>")
add_dependencies(vepro_cases_tests vepro)
gtest_discover_tests(vepro_cases_tests DISCOVERY_TIMEOUT 60)
