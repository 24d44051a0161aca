d6_add_bench(NAME bench-fr3 SOURCES bench_fr3.cpp LIBS d6_fr3)
