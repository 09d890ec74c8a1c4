# Benchmarks of the drawing reader and the outputs: importing the Rabbit drawing, plotting a Table 5-10 sized stream,
# G-code export; and the Rabbit main job on the VM.
add_executable(bench_cases bench_cases.cpp)
target_link_libraries(bench_cases PRIVATE vepro_export vepro_drawing benchmark::benchmark)
target_compile_definitions(bench_cases PRIVATE VEPRO_CASES_DRAWINGS="${PROJECT_SOURCE_DIR}/examples/cases")

# The Rabbit case's target (issue 6): assemble + run on one kernel, no file writing. Needs the main job's
# case directory (./scripts/main.sh writes out/rabbit); another one is given with VEPRO_RABBIT_DIR.
add_executable(bench_rabbit bench_rabbit.cpp)
target_link_libraries(bench_rabbit PRIVATE vepro_vm vepro_asm benchmark::benchmark)
target_compile_definitions(bench_rabbit PRIVATE VEPRO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Import of a 1 MB sheet of corpus icons (issue 14's speed target: 100 ms); needs scripts/fetch-corpus.sh.
add_executable(bench_svg_import bench_svg_import.cpp)
target_link_libraries(bench_svg_import PRIVATE vepro_drawing benchmark::benchmark)
target_compile_definitions(bench_svg_import PRIVATE VEPRO_CORPUS_DIR="${VEPRO_CORPUS_DIR}")

# G-code export at several tolerances (lines, bytes, CPU seconds); reads the main job's out/rabbit/stream.csv
# or a stream given on the command line.
add_executable(bench_gcode bench_gcode.cpp)
target_link_libraries(bench_gcode PRIVATE vepro_export)
target_compile_definitions(bench_gcode PRIVATE VEPRO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
