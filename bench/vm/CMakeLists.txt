# VM benchmarks: scalar interpretation, OUT streaming, and the Table 5-5 parallel speed-up.
add_executable(vm_bench vm_bench.cpp)
target_link_libraries(vm_bench PRIVATE vepro_vm vepro_amobs vepro_asm benchmark::benchmark)
target_include_directories(vm_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/vm)
target_compile_definitions(vm_bench PRIVATE VEPRO_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
