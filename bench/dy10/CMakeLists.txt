# ΔY10 benchmarks: speed (Google Benchmark, zstd for comparison) and the compression table (zstd -19, xz).
find_package(PkgConfig REQUIRED)
pkg_check_modules(DY10_BENCH_LIBS REQUIRED IMPORTED_TARGET libzstd liblzma)

add_executable(bench_dy10_speed bench_dy10_speed.cpp)
target_link_libraries(bench_dy10_speed PRIVATE vepro_dy10 benchmark::benchmark PkgConfig::DY10_BENCH_LIBS)

add_executable(bench_dy10_compression bench_dy10_compression.cpp)
target_link_libraries(bench_dy10_compression PRIVATE vepro_dy10 fmt::fmt PkgConfig::DY10_BENCH_LIBS)
