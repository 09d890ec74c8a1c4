# Fuzz target for the assembler (built with -DVEPRO_FUZZ=ON and clang). The libraries' sources are
# compiled into the target so that libFuzzer's coverage instrumentation reaches them.
set(fuzz_sources ${PROJECT_SOURCE_DIR}/isa/isa.cpp ${PROJECT_SOURCE_DIR}/object/vbin.cpp
    ${PROJECT_SOURCE_DIR}/assembler/parser.cpp ${PROJECT_SOURCE_DIR}/assembler/assembler.cpp ${PROJECT_SOURCE_DIR}/assembler/disassembler.cpp)
add_executable(fuzz_assembler fuzz_assembler.cpp ${fuzz_sources})
target_include_directories(fuzz_assembler PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(fuzz_assembler PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_assembler PRIVATE -fsanitize=fuzzer,address,undefined)
set_target_properties(fuzz_assembler PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/assembler)
