# vepro_asm: the assembler (source to object::Program) and the disassembler (back to source).
add_library(vepro_asm parser.cpp assembler.cpp disassembler.cpp)
target_link_libraries(vepro_asm PUBLIC vepro_object vepro_isa)
