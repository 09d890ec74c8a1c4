# Editor tests under Node.js with pinned npm packages (scripts/fetch-node-tests.sh installs them): vepro dap driven
# by @vscode/debugadapter-testsupport's DebugClient, the VS Code grammar tokenizing the examples, the extension
# packaged by vsce, and the docs' nvim-dap snippet in Neovim.
find_program(NODE node)
if(NODE)
  set(node_test ${NODE} --test)
else()  # a clear failure, never a silent skip
  set(node_test sh -c "echo 'error: node not found: scripts/setup.sh installs nodejs and npm' >&2; exit 1" --)
endif()
add_test(NAME editors.grammar COMMAND ${node_test} ${CMAKE_CURRENT_SOURCE_DIR}/grammar.test.js)
set_tests_properties(editors.grammar PROPERTIES LABELS "editors" TIMEOUT 300)
add_test(NAME editors.vsce_package COMMAND ${node_test} ${CMAKE_CURRENT_SOURCE_DIR}/vsce.test.js)
set_tests_properties(editors.vsce_package PROPERTIES LABELS "editors" TIMEOUT 300)
if(TARGET vepro)
  add_test(NAME editors.dap_client COMMAND ${node_test} ${CMAKE_CURRENT_SOURCE_DIR}/dap.test.js)
  set_tests_properties(editors.dap_client PROPERTIES LABELS "editors;debugger;cli" TIMEOUT 300 ENVIRONMENT "VEPRO=$<TARGET_FILE:vepro>")
  # The nvim-dap snippet of the docs in Debian's Neovim (scripts/setup.sh installs it), against vepro dap.
  add_test(NAME editors.nvim_snippet COMMAND ${node_test} ${CMAKE_CURRENT_SOURCE_DIR}/nvim.test.js)
  set_tests_properties(editors.nvim_snippet PROPERTIES LABELS "editors;debugger;cli" TIMEOUT 300 ENVIRONMENT "VEPRO=$<TARGET_FILE:vepro>")
endif()
