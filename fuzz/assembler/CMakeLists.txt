# Fuzz target for the assembler (built with -DVEPRO_FUZZ=ON and clang; the libraries are instrumented globally).
add_executable(fuzz_assembler fuzz_assembler.cpp)
target_link_libraries(fuzz_assembler PRIVATE vepro_asm)
target_link_options(fuzz_assembler PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_assembler PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/assembler)
