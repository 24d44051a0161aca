d6_add_bench(NAME bench-se3 SOURCES bench_se3.c LIBS se3)
