# The `vepro` executable: main.cpp plus one self-registering cmd_<name>.cpp per subcommand.
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(vepro main.cpp ${command_sources})
target_include_directories(vepro PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vepro PRIVATE CLI11::CLI11 spdlog::spdlog)
# Each component links its library here when its subcommand exists.
foreach(lib vepro_isa vepro_object vepro_dy10 vepro_amobs vepro_asm vepro_peripherals vepro_vm vepro_cases vepro_net)
  if(TARGET ${lib})
    target_link_libraries(vepro PRIVATE ${lib})
  endif()
endforeach()
