# libFuzzer targets for the ΔY10 decoder (built with -DVEPRO_FUZZ=ON and clang; the libraries are instrumented
# globally): the decoder on its own, and the fast decoder against the reference.
foreach(target fuzz_decode fuzz_fast_vs_reference)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE vepro_dy10)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/dy10)
endforeach()
