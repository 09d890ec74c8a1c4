# Editor tests under Node.js with pinned npm packages (scripts/fetch-node-tests.sh installs them): vepro dap driven
# by @vscode/debugadapter-testsupport's DebugClient, and the VS Code grammar tokenizing the examples.
find_program(NODE node)
if(NODE)
  set(node_test ${NODE} --test)
else()  # a clear failure, never a silent skip
  set(node_test sh -c "echo 'error: node not found: scripts/setup.sh installs nodejs and npm' >&2; exit 1" --)
endif()
add_test(NAME editors.grammar COMMAND ${node_test} ${CMAKE_CURRENT_SOURCE_DIR}/grammar.test.js)
set_tests_properties(editors.grammar PROPERTIES LABELS "editors" TIMEOUT 300)
if(TARGET vepro)
  add_test(NAME editors.dap_client COMMAND ${node_test} ${CMAKE_CURRENT_SOURCE_DIR}/dap.test.js)
  set_tests_properties(editors.dap_client PROPERTIES LABELS "editors;debugger;cli" TIMEOUT 300 ENVIRONMENT "VEPRO=$<TARGET_FILE:vepro>")
endif()
