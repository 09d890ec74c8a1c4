# Benchmark of vepro_amobs: time and peak memory vs K, and Clipper 6 on the same contour (bench-only dependency).
find_path(POLYCLIPPING_INCLUDE_DIR polyclipping/clipper.hpp REQUIRED)
find_library(POLYCLIPPING_LIBRARY polyclipping REQUIRED)
add_executable(amobs_bench offset_bench.cpp)
target_link_libraries(amobs_bench PRIVATE vepro_amobs ${POLYCLIPPING_LIBRARY} benchmark::benchmark)
target_include_directories(amobs_bench PRIVATE ${PROJECT_SOURCE_DIR} ${POLYCLIPPING_INCLUDE_DIR})
add_executable(amobs_fig35 fig35.cpp)
target_link_libraries(amobs_fig35 PRIVATE vepro_amobs)
target_include_directories(amobs_fig35 PRIVATE ${PROJECT_SOURCE_DIR})
