# Benchmarks of vepro_cases: importing the Rabbit drawing and plotting a Table 5-10 sized stream.
add_executable(bench_cases bench_cases.cpp)
target_link_libraries(bench_cases PRIVATE vepro_cases benchmark::benchmark)
target_compile_definitions(bench_cases PRIVATE VEPRO_CASES_DRAWINGS="${PROJECT_SOURCE_DIR}/examples/cases")
