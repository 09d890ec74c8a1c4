# Tests of vepro_amobs; Clipper 6 (libpolyclipping) is the independent reference, linked here only.
find_path(POLYCLIPPING_INCLUDE_DIR polyclipping/clipper.hpp REQUIRED)
find_library(POLYCLIPPING_LIBRARY polyclipping REQUIRED)

foreach(name amobs_test amobs_thesis_test)
  add_executable(${name})
  target_link_libraries(${name} PRIVATE vepro_amobs ${POLYCLIPPING_LIBRARY} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${POLYCLIPPING_INCLUDE_DIR})
endforeach()
target_sources(amobs_test PRIVATE offset_test.cpp clipper_cross_test.cpp metrics_test.cpp fuzz_regression_test.cpp
  bitmap_cross_test.cpp segment_tree_test.cpp staircase_test.cpp)
target_sources(amobs_thesis_test PRIVATE thesis_cases_test.cpp bitmap_many_test.cpp)
target_link_libraries(amobs_thesis_test PRIVATE vepro_drawing)
target_compile_definitions(amobs_thesis_test PRIVATE
  VEPRO_RABBIT_SVG="${PROJECT_SOURCE_DIR}/examples/cases/rabbit/rabbit.svg")
target_link_libraries(amobs_test PRIVATE vepro_drawing)
target_compile_definitions(amobs_test PRIVATE VEPRO_CORPUS_DIR="${VEPRO_CORPUS_DIR}")
target_sources(amobs_test PRIVATE drawing_cross_test.cpp)
gtest_discover_tests(amobs_test)
# Clipper needs about a second per dense offset: too slow for the sanitizer runs.
gtest_discover_tests(amobs_thesis_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow)

# The `vepro offset` command end to end, when the CLI is part of the build.
if(TARGET vepro)
  add_executable(amobs_cli_test cli_test.cpp)
  target_link_libraries(amobs_cli_test PRIVATE GTest::gtest_main)
  target_include_directories(amobs_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(amobs_cli_test PRIVATE VEPRO_BINARY="$<TARGET_FILE:vepro>")
  add_dependencies(amobs_cli_test vepro)
  gtest_discover_tests(amobs_cli_test)
endif()
