# Tests of every component: one sub-folder per component, each with its own CMakeLists.txt.
foreach(component ${VEPRO_COMPONENTS})  # the list lives in the top-level CMakeLists.txt
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
add_subdirectory(editors)  # Node.js tests of vepro dap and the VS Code grammar

# The multi-threaded suites (ctest label `threads`): the ThreadSanitizer build compiles only these.
add_custom_target(threaded_tests)
foreach(target vm_stress_tests peripherals_tmu_threads_tests debugger_dap_tests test_net test_net_cli vepro)
  if(TARGET ${target})
    add_dependencies(threaded_tests ${target})
  endif()
endforeach()

# docs/design/architecture.md names only folders and files that exist, and every built top-level folder.
add_test(NAME docs.architecture COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture_doc.cmake)

# Every relative markdown link in README.md, docs/ and examples/ reaches a file (and a heading, when it names one),
# and every docs/ path the tree names exists.
add_test(NAME docs.links COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_links.sh ${PROJECT_SOURCE_DIR})
