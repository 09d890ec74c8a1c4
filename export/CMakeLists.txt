# vepro_export: what a setpoint stream becomes for people and machines: the stream CSV reader, G-code and its
# fitter, plots, the 3D viewer page, the size table and progress bars.
add_library(vepro_export STATIC
  stream_csv.cpp stream_parts.cpp gcode.cpp gcode_fit.cpp post/post.cpp plot.cpp plot_render.cpp viewer.cpp summary_table.cpp progress.cpp)
target_include_directories(vepro_export PUBLIC ${PROJECT_SOURCE_DIR})
# Setpoints and PLC words come from peripherals/; plot.h shares drawing/'s 2D point (Vec2).
target_link_libraries(vepro_export PUBLIC vepro_peripherals vepro_drawing)
# Plots are drawn with cairo (Debian libcairo2-dev): PNG, SVG and PDF from one drawing routine.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo fontconfig)  # GLOBAL: the tests decode PNGs with it
find_package(PNG REQUIRED)  # writes the plots' PNGs as 8-bit palette images (Debian libpng-dev)
target_link_libraries(vepro_export PRIVATE PkgConfig::CAIRO PNG::PNG)

# `vepro view` bundles three.js into every page it writes: the minified module of the pinned npm package
# (web/package-lock.json), which scripts/fetch-web.sh installs into VEPRO_WEB_DIR; it and the viewer's page and
# script (export/viewer/) become generated sources.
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
  target_sources(vepro_export PRIVATE "${output}")
endfunction()
vepro_embed("${VEPRO_THREE_MODULE}" kThreeModule)
vepro_embed("${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js" kViewerScript)
vepro_embed("${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html" kViewerPage)
