# Benchmark of the outputs: G-code export at several tolerances (lines, bytes, CPU seconds); reads the main job's
# out/rabbit/stream.csv or a stream given on the command line.
add_executable(bench_gcode bench_gcode.cpp)
target_link_libraries(bench_gcode PRIVATE vepro_export)
target_compile_definitions(bench_gcode PRIVATE VEPRO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
