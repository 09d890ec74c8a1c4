# libFuzzer target for the debugger's command lines (the libraries are instrumented globally).
add_executable(fuzz_commands fuzz_commands.cpp)
target_link_libraries(fuzz_commands PRIVATE vepro_debugger vepro_asm)
target_link_options(fuzz_commands PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_commands PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/debugger)

# libFuzzer target for vepro dap's frames and requests; launch gets one of the debugger tests' programs.
add_executable(fuzz_dap fuzz_dap.cpp)
target_link_libraries(fuzz_dap PRIVATE vepro_dap)
target_compile_definitions(fuzz_dap PRIVATE VEPRO_FUZZ_PROGRAMS="${PROJECT_SOURCE_DIR}/tests/debugger/programs")
target_link_options(fuzz_dap PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_dap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/debugger)
