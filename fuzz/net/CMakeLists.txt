# libFuzzer target for the frame decoder and every message decoder behind it.
# The decoder sources are compiled into the target so that the fuzzer sees their coverage.
add_executable(fuzz_frame fuzz_frame.cpp ${PROJECT_SOURCE_DIR}/net/protocol.cpp ${PROJECT_SOURCE_DIR}/net/messages.cpp)
target_include_directories(fuzz_frame PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fuzz_frame PRIVATE vepro_object)
target_compile_options(fuzz_frame PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_frame PRIVATE -fsanitize=fuzzer,address,undefined)
set_target_properties(fuzz_frame PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/net)
