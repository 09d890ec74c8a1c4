# libFuzzer target for the VM on random code words; the VM and peripherals sources are compiled in so that
# the fuzzer's coverage reaches them (the engines are linked as libraries).
set(vm_sources vm/code.cpp vm/kernel.cpp vm/machine.cpp vm/vector_unit.cpp
    peripherals/curve.cpp peripherals/dcu.cpp peripherals/fault.cpp peripherals/feed.cpp peripherals/mmu.cpp
    peripherals/plc.cpp peripherals/setpoint_io.cpp peripherals/tmu.cpp)
list(TRANSFORM vm_sources PREPEND ${PROJECT_SOURCE_DIR}/)
add_executable(fuzz_vm fuzz_vm.cpp ${vm_sources})
target_include_directories(fuzz_vm PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fuzz_vm PRIVATE vepro_isa vepro_object vepro_dy10 vepro_amobs Eigen3::Eigen Threads::Threads)
target_compile_options(fuzz_vm PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_vm PRIVATE -fsanitize=fuzzer,address,undefined)
set_target_properties(fuzz_vm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/vm)
