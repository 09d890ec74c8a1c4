# Tests of the ΔY10 codec, cursor, interpolator, container and the `vepro dy10` command.
add_executable(test_dy10 test_codec.cpp test_stream.cpp test_container.cpp)
target_link_libraries(test_dy10 PRIVATE vepro_dy10 GTest::gmock GTest::gtest_main)
gtest_discover_tests(test_dy10 DISCOVERY_TIMEOUT 60)

if(TARGET vepro)
  add_test(NAME dy10_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_dy10.sh $<TARGET_FILE:vepro>)
endif()
