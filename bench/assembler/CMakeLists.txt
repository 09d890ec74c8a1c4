# Benchmark of the assembler: lines per second on a generated 1,000,000-line program.
add_executable(bench_assembler bench_assembler.cpp)
target_link_libraries(bench_assembler PRIVATE vepro_asm)
