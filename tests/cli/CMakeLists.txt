# Properties of the whole `vepro` command line: every numeric option at the edges, every output over an input.
add_executable(vepro_cli_property_tests property_test.cpp)
target_link_libraries(vepro_cli_property_tests PRIVATE GTest::gtest_main Threads::Threads)
target_compile_definitions(vepro_cli_property_tests PRIVATE VEPRO_EXECUTABLE="$<TARGET_FILE:vepro>")
add_dependencies(vepro_cli_property_tests vepro)
gtest_discover_tests(vepro_cli_property_tests TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "cli" TIMEOUT 600)
