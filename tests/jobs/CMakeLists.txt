# Tests of vepro_jobs: the stream check, pocket, profile, engrave and drill planning on synthetic and public drawings, and the job folder
# through the `vepro` command (G-code read back by LinuxCNC's rs274 where it is installed).
add_executable(vepro_jobs_tests check_test.cpp pocket_test.cpp sequence_test.cpp finish_test.cpp budget_test.cpp tool_library_test.cpp profile_test.cpp engrave_test.cpp drill_test.cpp)
target_link_libraries(vepro_jobs_tests PRIVATE vepro_jobs GTest::gtest_main)
target_compile_definitions(vepro_jobs_tests PRIVATE VEPRO_CORPUS_DIR="${VEPRO_CORPUS_DIR}")
gtest_discover_tests(vepro_jobs_tests TEST_PREFIX "jobs." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "jobs" TIMEOUT 300)

add_executable(vepro_jobs_cli_tests cli_test.cpp library_cli_test.cpp)
target_link_libraries(vepro_jobs_cli_tests PRIVATE GTest::gtest_main)
target_include_directories(vepro_jobs_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(vepro_jobs_cli_tests PRIVATE VEPRO_EXECUTABLE="$<TARGET_FILE:vepro>"
                           VEPRO_CORPUS_DIR="${VEPRO_CORPUS_DIR}" VEPRO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(vepro_jobs_cli_tests vepro)
gtest_discover_tests(vepro_jobs_cli_tests TEST_PREFIX "jobs." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "jobs;cli" TIMEOUT 300)
