# Host CAN tests: UDP bus, sensor client against a protocol peer, SocketCAN
# (skipped where the kernel has no AF_CAN), and d6cat.
find_package(Threads REQUIRED)
d6_add_test(NAME test_can_udp_bus SOURCES test_can_udp_bus.cpp LIBS d6_can_host Threads::Threads)
d6_add_test(NAME test_can_client SOURCES test_can_client.cpp responder.cpp
            LIBS d6_can_host Threads::Threads)
d6_add_test(NAME test_can_socketcan SOURCES test_can_socketcan.cpp LIBS d6_can_host)
d6_add_test(NAME test_d6cat SOURCES test_d6cat.cpp responder.cpp LIBS d6_can_host Threads::Threads)
add_dependencies(test_d6cat d6cat)
