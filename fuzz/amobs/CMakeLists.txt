# libFuzzer target for the AMOBS engine (built with -DVEPRO_FUZZ=ON and clang). The engine's sources are
# compiled into the target so that libFuzzer's coverage instrumentation reaches them.
set(amobs_sources ${PROJECT_SOURCE_DIR}/amobs/offset.cpp ${PROJECT_SOURCE_DIR}/amobs/segment_grid.cpp
    ${PROJECT_SOURCE_DIR}/amobs/metrics.cpp)
add_executable(fuzz_offset fuzz_offset.cpp ${amobs_sources})
target_include_directories(fuzz_offset PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(fuzz_offset PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_offset PRIVATE -fsanitize=fuzzer,address,undefined)
set_target_properties(fuzz_offset PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/amobs)
