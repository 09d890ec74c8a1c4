# Tests of vepro_drawing: SVG path parsing and import; the importer against rsvg-convert.
add_executable(vepro_drawing_tests svg_path_test.cpp svg_import_test.cpp)
target_link_libraries(vepro_drawing_tests PRIVATE vepro_drawing GTest::gtest_main)
gtest_discover_tests(vepro_drawing_tests DISCOVERY_TIMEOUT 60)

# The importer against rsvg-convert (Debian librsvg2-bin) on hand-written drawings and the npm icon corpus
# (scripts/fetch-corpus.sh), compared as alpha masks read with libpng.
find_program(RSVG_CONVERT rsvg-convert REQUIRED)
find_package(PNG REQUIRED)
add_executable(vepro_svg_corpus_tests svg_corpus_test.cpp svg_raster.cpp)
target_link_libraries(vepro_svg_corpus_tests PRIVATE vepro_drawing PNG::PNG GTest::gtest_main)
target_compile_definitions(vepro_svg_corpus_tests PRIVATE VEPRO_RSVG_CONVERT="${RSVG_CONVERT}"
                           VEPRO_CORPUS_DIR="${VEPRO_CORPUS_DIR}" VEPRO_SVG_TEST_DRAWINGS="${CMAKE_CURRENT_SOURCE_DIR}/svg")
gtest_discover_tests(vepro_svg_corpus_tests DISCOVERY_TIMEOUT 60)
