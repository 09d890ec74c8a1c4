# Fuzz of every component: one sub-folder per component, each with its own CMakeLists.txt.
foreach(component isa object dy10 amobs assembler peripherals vm cases net cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
