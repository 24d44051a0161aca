# Host CAN tests: UDP bus, sensor client against a protocol peer, SocketCAN
# (in Debian's kernel under QEMU: tests/kernel), and d6cat.
find_package(Threads REQUIRED)
d6_add_test(NAME test_can_udp_bus SOURCES test_can_udp_bus.cpp LIBS d6_can_host Threads::Threads)
d6_add_test(NAME test_can_client SOURCES test_can_client.cpp responder.cpp
            LIBS d6_can_host Threads::Threads)
# test_can_socketcan runs in the guest on vcan0 (FD) and vcan1 (classic);
# run directly it skips where the kernel has no AF_CAN.
include(${CMAKE_SOURCE_DIR}/tests/kernel/guest.cmake)
add_executable(test_can_socketcan test_can_socketcan.cpp)
target_link_libraries(test_can_socketcan PRIVATE d6_can_host cmocka)
set_target_properties(test_can_socketcan PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
d6_add_guest_test(NAME test_can_socketcan SCRIPT ${CMAKE_SOURCE_DIR}/tests/kernel/guest/socketcan-unit.sh
  BINS $<TARGET_FILE:test_can_socketcan> ARGS $<TARGET_FILE:test_can_socketcan> TIMEOUT 400)
d6_add_test(NAME test_d6cat SOURCES test_d6cat.cpp responder.cpp LIBS d6_can_host Threads::Threads)
add_dependencies(test_d6cat d6cat)
