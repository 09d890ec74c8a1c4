# vepro_amobs: the AMOBS curve-offset engine (no dependency on the VM), plus its test-curve generators.
add_library(vepro_amobs keep_memory.cpp offset.cpp offset/clean.cpp offset/raw_loops.cpp offset/sweep.cpp
  offset/link.cpp offset/winding.cpp offset/check.cpp regularize.cpp segment_grid.cpp segment_tree.cpp metrics.cpp shapes.cpp svg.cpp)
target_include_directories(vepro_amobs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
