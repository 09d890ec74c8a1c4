# libFuzzer target for the debugger's command lines (the libraries are instrumented globally).
add_executable(fuzz_commands fuzz_commands.cpp)
target_link_libraries(fuzz_commands PRIVATE vepro_debugger vepro_asm)
target_link_options(fuzz_commands PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_commands PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/debugger)
