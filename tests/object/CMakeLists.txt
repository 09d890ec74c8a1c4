# Tests of vepro_object.
add_executable(vbin_test vbin_test.cpp)
target_link_libraries(vbin_test PRIVATE vepro_object GTest::gtest_main)
target_include_directories(vbin_test PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(vbin_test)
