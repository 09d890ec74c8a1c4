# Tests of vepro_asm: golden cases, round trips over the table, the examples and random programs, robustness.
add_executable(assembler_test golden_test.cpp roundtrip_test.cpp robustness_test.cpp)
target_link_libraries(assembler_test PRIVATE vepro_asm GTest::gtest_main)
target_include_directories(assembler_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(assembler_test PRIVATE
  VEPRO_CASES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/cases"
  VEPRO_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples/thesis")
gtest_discover_tests(assembler_test)

# The command line: assemble an example, disassemble it, reassemble, compare the bytes.
if(TARGET vepro)
  add_test(NAME cli_asm_disasm_roundtrip
    COMMAND ${CMAKE_COMMAND} -DVEPRO=$<TARGET_FILE:vepro> -DSOURCE=${PROJECT_SOURCE_DIR}/examples/thesis/table5-5.vasm
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_roundtrip -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_roundtrip.cmake)
endif()
