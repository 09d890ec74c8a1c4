# libFuzzer target for the VM on random code words (the libraries are instrumented globally).
add_executable(fuzz_vm fuzz_vm.cpp)
target_link_libraries(fuzz_vm PRIVATE vepro_vm)
target_link_options(fuzz_vm PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_vm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/vm)
