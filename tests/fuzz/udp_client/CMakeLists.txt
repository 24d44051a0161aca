d6_add_fuzz_target(NAME udp_client SOURCES fuzz_udp_client.cpp LIBS d6_can_host)
