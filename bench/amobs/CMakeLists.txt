# Benchmark of vepro_amobs: time and peak memory vs K and on the Rabbit, and Clipper 6 on the same contours (bench-only dependency).
find_path(POLYCLIPPING_INCLUDE_DIR polyclipping/clipper.hpp REQUIRED)
find_library(POLYCLIPPING_LIBRARY polyclipping REQUIRED)
add_executable(amobs_bench offset_bench.cpp)
target_link_libraries(amobs_bench PRIVATE vepro_amobs vepro_drawing ${POLYCLIPPING_LIBRARY} benchmark::benchmark)
target_compile_definitions(amobs_bench PRIVATE VEPRO_RABBIT_SVG="${PROJECT_SOURCE_DIR}/examples/cases/rabbit/rabbit.svg")
target_include_directories(amobs_bench PRIVATE ${PROJECT_SOURCE_DIR} ${POLYCLIPPING_INCLUDE_DIR})
add_executable(amobs_fig35 fig35.cpp)
target_link_libraries(amobs_fig35 PRIVATE vepro_amobs)
target_include_directories(amobs_fig35 PRIVATE ${PROJECT_SOURCE_DIR})
# Radius sweeps on public drawings with integer noise, AMOBS and Clipper in the same run (docs/design/amobs.md, "Speed").
add_executable(amobs_sweep sweep_bench.cpp)
target_link_libraries(amobs_sweep PRIVATE vepro_amobs vepro_drawing ${POLYCLIPPING_LIBRARY})
target_compile_definitions(amobs_sweep PRIVATE VEPRO_CORPUS_DIR="${VEPRO_CORPUS_DIR}"
  VEPRO_RABBIT_SVG="${PROJECT_SOURCE_DIR}/examples/cases/rabbit/rabbit.svg")
target_include_directories(amobs_sweep PRIVATE ${PROJECT_SOURCE_DIR} ${POLYCLIPPING_INCLUDE_DIR})
