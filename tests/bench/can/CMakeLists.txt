d6_add_bench(NAME bench-can SOURCES bench_can.c LIBS d6_can_codec)
find_package(Threads REQUIRED)
d6_add_bench(NAME bench-can-udp SOURCES bench_can_udp.cpp LIBS d6_can_host Threads::Threads)
