# vepro_asm: the assembler (source to object::Program) and the disassembler (back to source).
add_library(vepro_asm parser.cpp load.cpp expressions.cpp layout.cpp instructions.cpp finish.cpp assembler.cpp
            disassembler.cpp)
target_link_libraries(vepro_asm PUBLIC vepro_object vepro_isa)
# GCC 12 warns -Wrestrict on `"'" + std::string(...)` once the passes sit in separate files (GCC bug 105329, a
# false positive inside libstdc++'s operator+).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(vepro_asm PRIVATE -Wno-restrict)
endif()
