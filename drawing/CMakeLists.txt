# vepro_drawing: SVG, SVGZ and DXF drawings read into a material region and resampled into AMOBS base sets (`vepro import`).
add_library(vepro_drawing STATIC
  svg_path.cpp svg_attributes.cpp svg_stylesheet.cpp svg_document.cpp polyline.cpp svg_region.cpp region_union.cpp svg_import.cpp
  dxf_groups.cpp dxf_geometry.cpp dxf_reader.cpp dxf_chain.cpp drawing_import.cpp)
target_include_directories(vepro_drawing PUBLIC ${PROJECT_SOURCE_DIR})
# The importer reads XML with pugixml and unions the material region with Clipper 6 (Debian libpugixml-dev,
# libpolyclipping-dev; scripts/setup.sh installs both).
find_path(PUGIXML_INCLUDE_DIR pugixml.hpp REQUIRED)
find_library(PUGIXML_LIBRARY pugixml REQUIRED)
find_path(POLYCLIPPING_INCLUDE_DIR polyclipping/clipper.hpp REQUIRED)
find_library(POLYCLIPPING_LIBRARY polyclipping REQUIRED)
target_include_directories(vepro_drawing PRIVATE ${PUGIXML_INCLUDE_DIR} ${POLYCLIPPING_INCLUDE_DIR})
target_link_libraries(vepro_drawing PRIVATE ${PUGIXML_LIBRARY} ${POLYCLIPPING_LIBRARY})

# DXF through dxflib (QCAD's reader, Debian libdxflib-dev, found by pkg-config), SVGZ through zlib.
find_package(PkgConfig REQUIRED)
pkg_check_modules(DXFLIB REQUIRED IMPORTED_TARGET dxflib)
find_package(ZLIB REQUIRED)
target_link_libraries(vepro_drawing PRIVATE PkgConfig::DXFLIB ZLIB::ZLIB)
