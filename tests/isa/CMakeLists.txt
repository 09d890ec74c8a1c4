# Tests of vepro_isa.
add_executable(isa_test isa_test.cpp)
target_link_libraries(isa_test PRIVATE vepro_isa GTest::gtest_main)
target_include_directories(isa_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(isa_test PRIVATE VEPRO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(isa_test)
