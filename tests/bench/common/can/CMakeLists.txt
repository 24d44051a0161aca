# bench-can: bus budget with worst-case stuffing, codec pack/unpack (common/can).
d6_add_bench(NAME bench-can SOURCES bench_can.c LIBS d6_can_codec)
