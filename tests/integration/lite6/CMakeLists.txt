# The native Lite6 client against the emulator (free loopback ports: no root, parallel-safe).
d6_add_test(NAME test_lite6_client SOURCES test_lite6_client.cpp LIBS d6_lite6 TIMEOUT 120)
add_dependencies(test_lite6_client lite6-emu)
