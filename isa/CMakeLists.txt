# vepro_isa: the instruction table and the encoding of one instruction.
add_library(vepro_isa isa.cpp)
target_include_directories(vepro_isa PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
