# libFuzzer target for the SVG importer (document scanner, path data parser, flattening and sampling).
add_executable(fuzz_svg fuzz_svg.cpp)
target_link_libraries(fuzz_svg PRIVATE vepro_cases)
target_compile_options(fuzz_svg PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_svg PRIVATE -fsanitize=fuzzer,address,undefined)
set_target_properties(fuzz_svg PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/cases)
