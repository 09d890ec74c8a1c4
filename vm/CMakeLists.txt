# vepro_vm: the kernels, the vector unit and the machine that wires them to the peripherals.
add_library(vepro_vm code.cpp kernel.cpp machine.cpp vector_unit.cpp offset_memo.cpp)
target_include_directories(vepro_vm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(vepro_vm PUBLIC vepro_peripherals vepro_isa vepro_object PRIVATE vepro_dy10 vepro_amobs Eigen3::Eigen)
