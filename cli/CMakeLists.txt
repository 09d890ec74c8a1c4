# The `vepro` executable: main.cpp plus one self-registering cmd_<name>.cpp per subcommand (and what several share).
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(vepro main.cpp job_options.cpp number_option.cpp file_options.cpp ${command_sources})
target_include_directories(vepro PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vepro PRIVATE CLI11::CLI11 spdlog::spdlog)
# Each component's library (target vepro_<component>; the assembler's is vepro_asm) links when it exists.
foreach(component ${VEPRO_COMPONENTS} asm dap)
  if(TARGET vepro_${component})
    target_link_libraries(vepro PRIVATE vepro_${component})
  endif()
endforeach()

# `vepro --version`: the project version and the git commit, regenerated at every build (cmake/version.cmake).
set(version_header ${CMAKE_CURRENT_BINARY_DIR}/generated/vepro_version.h)
add_custom_target(vepro_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${version_header} -DVERSION=${PROJECT_VERSION}
          -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${version_header}
  COMMENT "vepro_version.h")
add_dependencies(vepro vepro_version)
target_sources(vepro PRIVATE manual.cpp)
target_include_directories(vepro PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# The man page and the completions, written by the binary from its own command table (cli/manual.h).
set(manual_files ${CMAKE_CURRENT_BINARY_DIR}/vepro.1 ${CMAKE_CURRENT_BINARY_DIR}/vepro.bash ${CMAKE_CURRENT_BINARY_DIR}/_vepro)
add_custom_command(
  OUTPUT ${manual_files}
  COMMAND ${CMAKE_COMMAND} -DVEPRO=$<TARGET_FILE:vepro> -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/manual.cmake
  DEPENDS vepro ${PROJECT_SOURCE_DIR}/cmake/manual.cmake
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "vepro.1, bash and zsh completion")
add_custom_target(vepro_manual ALL DEPENDS ${manual_files})

include(GNUInstallDirs)
install(TARGETS vepro RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vepro.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vepro.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME vepro)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_vepro DESTINATION ${CMAKE_INSTALL_DATADIR}/zsh/vendor-completions)
