# libFuzzer target for the ΔY10 decoder (built with -DVEPRO_FUZZ=ON and clang; the libraries are instrumented globally).
add_executable(fuzz_decode fuzz_decode.cpp)
target_link_libraries(fuzz_decode PRIVATE vepro_dy10)
target_link_options(fuzz_decode PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_decode PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/dy10)
