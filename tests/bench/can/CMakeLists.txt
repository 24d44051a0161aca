d6_add_bench(NAME bench-can SOURCES bench_can.c LIBS d6_can_codec)
