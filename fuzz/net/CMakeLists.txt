# libFuzzer target for the frame decoder and every message decoder behind it (the libraries are instrumented globally).
add_executable(fuzz_frame fuzz_frame.cpp)
target_link_libraries(fuzz_frame PRIVATE vepro_net)
target_link_options(fuzz_frame PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_frame PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/net)
