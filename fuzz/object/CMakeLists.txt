# Fuzz target for the .vbin reader (built with -DVEPRO_FUZZ=ON and clang; the libraries are instrumented globally).
add_executable(fuzz_vbin fuzz_vbin.cpp)
target_link_libraries(fuzz_vbin PRIVATE vepro_asm vepro_object)
target_link_options(fuzz_vbin PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_vbin PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/object)
