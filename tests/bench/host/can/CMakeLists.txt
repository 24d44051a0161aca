# bench-can-udp: round trip through the host's udp: CAN bus (host/can).
find_package(Threads REQUIRED)
d6_add_bench(NAME bench-can-udp SOURCES bench_can_udp.cpp LIBS d6_can_host Threads::Threads)
