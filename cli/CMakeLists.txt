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
