# libFuzzer target for the AMOBS engine (built with -DVEPRO_FUZZ=ON and clang; the libraries are instrumented globally).
add_executable(fuzz_offset fuzz_offset.cpp)
target_link_libraries(fuzz_offset PRIVATE vepro_amobs)
target_link_options(fuzz_offset PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_offset PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/amobs)
