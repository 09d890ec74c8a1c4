# Tests of vepro_cases: SVG path parsing and import, the case generators, plots, PNG, size table, progress bar;
# and, in a separate executable that needs the whole `vepro` binary, the import and plot subcommands.
add_executable(vepro_cases_tests
  svg_path_test.cpp svg_import_test.cpp cases_test.cpp plot_test.cpp table_progress_test.cpp)
target_link_libraries(vepro_cases_tests PRIVATE vepro_cases GTest::gtest_main)
target_compile_definitions(vepro_cases_tests PRIVATE VEPRO_CASES_DRAWINGS="${PROJECT_SOURCE_DIR}/examples/cases")
gtest_discover_tests(vepro_cases_tests DISCOVERY_TIMEOUT 60)

add_executable(vepro_cases_cli_tests cli_test.cpp)
target_link_libraries(vepro_cases_cli_tests PRIVATE GTest::gtest_main)
target_compile_definitions(vepro_cases_cli_tests PRIVATE VEPRO_EXECUTABLE="$<TARGET_FILE:vepro>")
add_dependencies(vepro_cases_cli_tests vepro)
gtest_discover_tests(vepro_cases_cli_tests DISCOVERY_TIMEOUT 60)
