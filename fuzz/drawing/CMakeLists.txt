# libFuzzer target for the SVG importer (built with -DVEPRO_FUZZ=ON and clang; the libraries are instrumented globally).
add_executable(fuzz_svg fuzz_svg.cpp)
target_link_libraries(fuzz_svg PRIVATE vepro_drawing)
target_link_options(fuzz_svg PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_svg PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/drawing)
