# Benchmarks of the Delta6 double-precision model (make bench).
d6_add_bench(NAME bench-delta6 SOURCES bench_delta6.c LIBS delta6 m)
