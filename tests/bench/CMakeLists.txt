# Benchmarks: a small timing helper and one folder per component's benchmark.
add_library(d6_bench_util STATIC util/d6_bench.c)
target_include_directories(d6_bench_util PUBLIC util)
d6_add_subdirectories()
