# Debugger tests: scripted sessions with expected transcripts, the schedule and undo against the VM, vepro dap's
# framing and requests, and the command line (script mode, a person typing at a pseudo-terminal, vepro run --trace).
add_executable(debugger_tests transcript_test.cpp session_test.cpp)
target_link_libraries(debugger_tests PRIVATE vepro_debugger vepro_asm GTest::gtest_main)
target_include_directories(debugger_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/vm)
target_compile_definitions(debugger_tests PRIVATE VEPRO_DEBUGGER_TESTS="${CMAKE_CURRENT_SOURCE_DIR}"
                                                  VEPRO_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
gtest_discover_tests(debugger_tests TEST_PREFIX "debugger." PROPERTIES LABELS "debugger"
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# vepro dap's server runs a reader thread beside the request loop (and a client thread in the pause test):
# its own executable, labelled `threads` for the ThreadSanitizer run (one label: gtest_discover_tests passes a
# list of labels on as separate properties).
add_executable(debugger_dap_tests dap_test.cpp dap_running_test.cpp dap_conformance_test.cpp)
target_link_libraries(debugger_dap_tests PRIVATE vepro_dap vepro_debugger vepro_asm GTest::gtest_main)
target_include_directories(debugger_dap_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/vm)
target_compile_definitions(debugger_dap_tests PRIVATE VEPRO_DEBUGGER_TESTS="${CMAKE_CURRENT_SOURCE_DIR}"
                                                      VEPRO_EXAMPLES="${PROJECT_SOURCE_DIR}/examples"
                                                      VEPRO_SANITIZED=$<BOOL:${VEPRO_SANITIZE}>)
gtest_discover_tests(debugger_dap_tests TEST_PREFIX "debugger." PROPERTIES LABELS threads TIMEOUT 120
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

if(TARGET vepro)
  add_executable(debugger_cli_tests cli_test.cpp)
  target_link_libraries(debugger_cli_tests PRIVATE vepro_debugger vepro_asm GTest::gtest_main util)
  target_include_directories(debugger_cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/vm)
  target_compile_definitions(debugger_cli_tests PRIVATE VEPRO_DEBUGGER_TESTS="${CMAKE_CURRENT_SOURCE_DIR}"
                                                        VEPRO_EXAMPLES="${PROJECT_SOURCE_DIR}/examples"
                                                        VEPRO="$<TARGET_FILE:vepro>")
  add_dependencies(debugger_cli_tests vepro)
  gtest_discover_tests(debugger_cli_tests TEST_PREFIX "debugger." PROPERTIES LABELS "debugger;cli"
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
