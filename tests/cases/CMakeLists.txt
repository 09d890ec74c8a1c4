# Tests of vepro_cases: the case generators; in separate executables that need the whole `vepro` binary, the import
# and plot subcommands, and the batch driver with LinuxCNC's rs274 and HAL reading its outputs (skipped when
# linuxcnc-uspace is not installed).
add_executable(vepro_cases_tests cases_test.cpp)
target_link_libraries(vepro_cases_tests PRIVATE vepro_cases GTest::gtest_main)
target_compile_definitions(vepro_cases_tests PRIVATE VEPRO_CASES_DRAWINGS="${PROJECT_SOURCE_DIR}/examples/cases")
gtest_discover_tests(vepro_cases_tests DISCOVERY_TIMEOUT 60)

add_executable(vepro_cases_cli_tests cli_test.cpp)
target_link_libraries(vepro_cases_cli_tests PRIVATE GTest::gtest_main)
target_include_directories(vepro_cases_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(vepro_cases_cli_tests PRIVATE VEPRO_EXECUTABLE="$<TARGET_FILE:vepro>")
add_dependencies(vepro_cases_cli_tests vepro)
gtest_discover_tests(vepro_cases_cli_tests DISCOVERY_TIMEOUT 60)

add_executable(vepro_cases_linuxcnc_tests linuxcnc_test.cpp)
target_link_libraries(vepro_cases_linuxcnc_tests PRIVATE GTest::gtest_main)
target_include_directories(vepro_cases_linuxcnc_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(vepro_cases_linuxcnc_tests PRIVATE VEPRO_EXECUTABLE="$<TARGET_FILE:vepro>"
                           VEPRO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(vepro_cases_linuxcnc_tests vepro vepro_gen_cases)
# Each test runs the batch driver on one case (about 30 s on the loaded machine): slow.
gtest_discover_tests(vepro_cases_linuxcnc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow TIMEOUT 300)

# The `hal` stream through LinuxCNC HAL (streamer -> sampler at 1 kHz under halrun, as an unprivileged user): every
# sample back once and unchanged. About 5 s of it is the 1 kHz replay; slow because it needs halrun. Exit 77: skipped.
add_test(NAME LinuxCnc.HalReplay
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hal_replay.sh $<TARGET_FILE:vepro> ${CMAKE_CURRENT_BINARY_DIR}/hal_replay)
set_tests_properties(LinuxCnc.HalReplay PROPERTIES LABELS slow SKIP_RETURN_CODE 77 TIMEOUT 300
                     RESOURCE_LOCK linuxcnc_hal)

# run-all.sh with vepro outside the build tree needs --gen-cases; vepro_gen_cases --help shows no build path.
add_test(NAME cases.run_all_gen_cases
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_all_gen_cases.sh $<TARGET_FILE:vepro> $<TARGET_FILE:vepro_gen_cases>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/run_all_gen_cases)
set_tests_properties(cases.run_all_gen_cases PROPERTIES TIMEOUT 300)

# The README's case table equals what the batch driver measures now (issue 17: figures that cannot drift). All
# five cases, about a minute: slow.
# The README's quick start, run as written on the shipped sample parts (a few seconds).
add_test(NAME cases.readme_quick_start
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readme_quick_start.sh $<TARGET_FILE:vepro> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/readme_quick_start)
add_test(NAME cases.readme_figures
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readme_figures.sh $<TARGET_FILE:vepro> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/readme_figures)
set_tests_properties(cases.readme_figures PROPERTIES LABELS slow TIMEOUT 900)
