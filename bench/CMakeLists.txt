# Bench of every component: one sub-folder per component, each with its own CMakeLists.txt.
foreach(component ${VEPRO_COMPONENTS})  # the list lives in the top-level CMakeLists.txt
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
