# vepro_cases: SVG import, the five thesis cases' data generators, stream plots and the 3D viewer page, G-code
# export, the size table, progress bars.
add_library(vepro_cases STATIC
  svg_path.cpp svg_attributes.cpp svg_stylesheet.cpp svg_document.cpp polyline.cpp svg_region.cpp region_union.cpp svg_import.cpp
  pocketing.cpp finishing.cpp case_files.cpp
  stream_csv.cpp stream_parts.cpp gcode.cpp gcode_fit.cpp plot.cpp plot_render.cpp viewer.cpp summary_table.cpp progress.cpp)
target_include_directories(vepro_cases PUBLIC ${PROJECT_SOURCE_DIR})
# The importer reads XML with pugixml and unions the material region with Clipper 6 (Debian libpugixml-dev,
# libpolyclipping-dev; scripts/setup.sh installs both).
find_path(PUGIXML_INCLUDE_DIR pugixml.hpp REQUIRED)
find_library(PUGIXML_LIBRARY pugixml REQUIRED)
find_path(POLYCLIPPING_INCLUDE_DIR polyclipping/clipper.hpp REQUIRED)
find_library(POLYCLIPPING_LIBRARY polyclipping REQUIRED)
target_include_directories(vepro_cases PRIVATE ${PUGIXML_INCLUDE_DIR} ${POLYCLIPPING_INCLUDE_DIR})
target_link_libraries(vepro_cases PRIVATE ${PUGIXML_LIBRARY} ${POLYCLIPPING_LIBRARY})
# Plots are drawn with cairo (Debian libcairo2-dev): PNG, SVG and PDF from one drawing routine.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo fontconfig)  # GLOBAL: the tests decode PNGs with it
find_package(PNG REQUIRED)  # writes the plots' PNGs as 8-bit palette images (Debian libpng-dev)
target_link_libraries(vepro_cases PRIVATE PkgConfig::CAIRO PNG::PNG)

# Writes every case's data files into one folder; finds the SVG drawings in examples/cases by default.
add_executable(vepro_gen_cases gen_cases.cpp)
target_link_libraries(vepro_gen_cases PRIVATE vepro_cases CLI11::CLI11)
target_compile_definitions(vepro_gen_cases PRIVATE VEPRO_CASES_DRAWINGS="${PROJECT_SOURCE_DIR}/examples/cases")

target_link_libraries(vepro_cases PUBLIC vepro_peripherals)

# `vepro view` bundles three.js into every page it writes: the minified module of the pinned npm package
# (web/package-lock.json), which scripts/fetch-web.sh installs into VEPRO_WEB_DIR; it and the viewer's page and
# script (cases/viewer/) become generated sources.
set(VEPRO_THREE_MODULE "${VEPRO_WEB_DIR}/node_modules/three/build/three.module.min.js")
if(NOT EXISTS "${VEPRO_THREE_MODULE}")
  message(FATAL_ERROR "three.js for `vepro view` is missing: ${VEPRO_THREE_MODULE} not found. "
                      "Run scripts/fetch-web.sh (it installs the pinned npm packages into build/web), "
                      "or point -DVEPRO_WEB_DIR at a folder it filled.")
endif()
function(vepro_embed input symbol)
  set(output "${CMAKE_CURRENT_BINARY_DIR}/embedded_${symbol}.cpp")
  add_custom_command(OUTPUT "${output}"
                     COMMAND ${CMAKE_COMMAND} -DIN=${input} -DOUT=${output} -DNAME=${symbol} -P ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
                     DEPENDS "${input}" ${PROJECT_SOURCE_DIR}/cmake/embed.cmake VERBATIM)
  target_sources(vepro_cases PRIVATE "${output}")
endfunction()
vepro_embed("${VEPRO_THREE_MODULE}" kThreeModule)
vepro_embed("${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js" kViewerScript)
vepro_embed("${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html" kViewerPage)
