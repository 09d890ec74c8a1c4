# Benchmarks of the thesis cases: importing the Rabbit drawing and plotting a Table 5-10 sized stream; the Rabbit
# main job on the VM.
add_executable(bench_cases bench_cases.cpp)
target_link_libraries(bench_cases PRIVATE vepro_export vepro_drawing benchmark::benchmark)
target_compile_definitions(bench_cases PRIVATE VEPRO_CASES_DRAWINGS="${PROJECT_SOURCE_DIR}/examples/cases")

# The Rabbit case's target (issue 6): assemble + run on one kernel, no file writing. Needs the main job's
# case directory (./scripts/main.sh writes out/rabbit); another one is given with VEPRO_RABBIT_DIR.
add_executable(bench_rabbit bench_rabbit.cpp)
target_link_libraries(bench_rabbit PRIVATE vepro_vm vepro_asm benchmark::benchmark)
target_compile_definitions(bench_rabbit PRIVATE VEPRO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
