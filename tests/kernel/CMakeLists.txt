# Tests in Debian's kernel under QEMU (run-in-guest), label `kernel`: the
# sensor end to end on socketcan:vcan0, interop with can-utils and cantools,
# and a bus whose interface goes down and up. The SocketCAN unit test itself
# is registered with its sources (tests/unit/can_host).
include(${CMAKE_CURRENT_SOURCE_DIR}/guest.cmake)

d6_add_guest_test(NAME kernel-virtual-sensor SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/guest/virtual-sensor.sh
  BINS $<TARGET_FILE:test-virtual-sensor> $<TARGET_FILE:delta6-virtual>
  ARGS $<TARGET_FILE:test-virtual-sensor> LABELS integration)
