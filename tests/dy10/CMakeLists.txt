# Tests of the ΔY10 codec, cursor, interpolator, container, the fast decoder against the reference, and the
# `vepro dy10` command.
add_executable(test_dy10 test_codec.cpp test_stream.cpp test_container.cpp test_fast.cpp)
target_link_libraries(test_dy10 PRIVATE vepro_dy10 GTest::gmock GTest::gtest_main)
gtest_discover_tests(test_dy10 DISCOVERY_TIMEOUT 60)

# The benchmark data (the project's cases from examples/cases, the synthetic trajectories) through both decoders.
add_executable(test_dy10_cases test_cases.cpp)
target_link_libraries(test_dy10_cases PRIVATE vepro_dy10 vepro_cases GTest::gtest_main)
target_include_directories(test_dy10_cases PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_dy10_cases PRIVATE VEPRO_CASES_DRAWINGS="${PROJECT_SOURCE_DIR}/examples/cases")
gtest_discover_tests(test_dy10_cases DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

if(TARGET vepro)
  add_test(NAME dy10_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_dy10.sh $<TARGET_FILE:vepro>)
endif()
