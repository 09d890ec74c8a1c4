# libFuzzer target for the ΔY10 decoder; the library sources are compiled in so the fuzzer sees their coverage.
set(dy10_sources encode.cpp decode.cpp info.cpp stream.cpp container.cpp)
list(TRANSFORM dy10_sources PREPEND ${PROJECT_SOURCE_DIR}/dy10/)
add_executable(fuzz_decode fuzz_decode.cpp ${dy10_sources})
target_include_directories(fuzz_decode PRIVATE ${PROJECT_SOURCE_DIR})
# Undefined behaviour aborts, so the fuzzer reports it as a crash.
target_compile_options(fuzz_decode PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(fuzz_decode PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_decode PRIVATE fmt::fmt)
set_target_properties(fuzz_decode PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/dy10)
