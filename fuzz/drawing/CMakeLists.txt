# libFuzzer target for the SVG importer (built with -DVEPRO_FUZZ=ON and clang; the libraries are instrumented globally).
add_executable(fuzz_svg fuzz_svg.cpp)
target_link_libraries(fuzz_svg PRIVATE vepro_drawing)
target_link_options(fuzz_svg PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_svg PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/drawing)

# The same for the DXF import; seeds in corpus/dxf (a mode byte, then the file).
add_executable(fuzz_dxf fuzz_dxf.cpp)
target_link_libraries(fuzz_dxf PRIVATE vepro_drawing)
target_link_options(fuzz_dxf PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_dxf PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/drawing)
