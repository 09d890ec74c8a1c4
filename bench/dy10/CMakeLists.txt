# ΔY10 benchmarks: speed (Google Benchmark, zstd for comparison) and the compression table (zstd -19, xz), on
# synthetic trajectories and the base curves of the project's cases (vepro_cases, drawings in examples/cases).
find_package(PkgConfig REQUIRED)
pkg_check_modules(DY10_BENCH_LIBS REQUIRED IMPORTED_TARGET libzstd liblzma)

foreach(bench bench_dy10_speed bench_dy10_compression)
  add_executable(${bench} ${bench}.cpp)
  target_link_libraries(${bench} PRIVATE vepro_dy10 vepro_cases fmt::fmt PkgConfig::DY10_BENCH_LIBS)
  target_compile_definitions(${bench} PRIVATE VEPRO_CASES_DRAWINGS="${PROJECT_SOURCE_DIR}/examples/cases")
endforeach()
target_link_libraries(bench_dy10_speed PRIVATE benchmark::benchmark)
