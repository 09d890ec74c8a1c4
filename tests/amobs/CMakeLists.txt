# Tests of vepro_amobs; Clipper 6 (libpolyclipping) is the independent reference, linked here only.
find_path(POLYCLIPPING_INCLUDE_DIR polyclipping/clipper.hpp REQUIRED)
find_library(POLYCLIPPING_LIBRARY polyclipping REQUIRED)

add_executable(amobs_test offset_test.cpp clipper_cross_test.cpp metrics_test.cpp)
target_link_libraries(amobs_test PRIVATE vepro_amobs ${POLYCLIPPING_LIBRARY} GTest::gtest_main)
target_include_directories(amobs_test PRIVATE ${PROJECT_SOURCE_DIR} ${POLYCLIPPING_INCLUDE_DIR})
gtest_discover_tests(amobs_test)
