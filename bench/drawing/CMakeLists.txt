# Benchmark of the drawing reader: importing a 1 MB sheet of corpus icons (target 100 ms); needs scripts/fetch-corpus.sh.
add_executable(bench_svg_import bench_svg_import.cpp)
target_link_libraries(bench_svg_import PRIVATE vepro_drawing benchmark::benchmark)
target_compile_definitions(bench_svg_import PRIVATE VEPRO_CORPUS_DIR="${VEPRO_CORPUS_DIR}")
