# libFuzzer targets for the AMOBS engine (built with -DVEPRO_FUZZ=ON and clang; the libraries are instrumented globally).
add_executable(fuzz_offset fuzz_offset.cpp)
target_link_libraries(fuzz_offset PRIVATE vepro_amobs)
target_link_options(fuzz_offset PRIVATE -fsanitize=fuzzer)
# The differential target against Clipper 6 (libpolyclipping, the tests' reference) on staircase outlines.
find_path(POLYCLIPPING_INCLUDE_DIR polyclipping/clipper.hpp REQUIRED)
find_library(POLYCLIPPING_LIBRARY polyclipping REQUIRED)
add_executable(fuzz_staircase fuzz_staircase.cpp)
target_link_libraries(fuzz_staircase PRIVATE vepro_amobs ${POLYCLIPPING_LIBRARY})
target_include_directories(fuzz_staircase PRIVATE ${PROJECT_SOURCE_DIR} ${POLYCLIPPING_INCLUDE_DIR})
target_link_options(fuzz_staircase PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_offset fuzz_staircase PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/amobs)
