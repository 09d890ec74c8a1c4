# Tests of the `vepro` command as a user runs it, one executable per concern.
add_executable(cli_bounded_test bounded_test.cpp)
target_link_libraries(cli_bounded_test PRIVATE GTest::gtest_main)
target_include_directories(cli_bounded_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(cli_bounded_test PRIVATE VEPRO_BINARY="$<TARGET_FILE:vepro>")
add_dependencies(cli_bounded_test vepro)
gtest_discover_tests(cli_bounded_test TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "cli" TIMEOUT 120)
