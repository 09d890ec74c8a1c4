# Fuzz targets of every component: one sub-folder per component, each with its own CMakeLists.txt.
# `fuzzers` builds all of them (and only what they need), which is what scripts/test.sh runs.
add_custom_target(fuzzers)
foreach(component ${VEPRO_COMPONENTS})  # the list lives in the top-level CMakeLists.txt
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
    get_property(targets DIRECTORY ${component} PROPERTY BUILDSYSTEM_TARGETS)
    if(targets)
      add_dependencies(fuzzers ${targets})
    endif()
  endif()
endforeach()
