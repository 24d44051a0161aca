# Tests in Debian's kernel under QEMU (run-in-guest), label `kernel`: the
# sensor end to end on socketcan:vcan0, interop with can-utils and cantools,
# and a bus whose interface goes down and up. The SocketCAN unit test itself
# is registered with its sources (tests/unit/host/can).
include(${CMAKE_CURRENT_SOURCE_DIR}/guest.cmake)

d6_add_guest_test(NAME kernel_virtual_sensor SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/guest/virtual-sensor.sh
  BINS $<TARGET_FILE:test-virtual-sensor> $<TARGET_FILE:delta6-virtual>
  ARGS $<TARGET_FILE:test-virtual-sensor> LABELS integration TIMEOUT 600)

# can-utils and cantools: candump -L logs the stream, cantools decodes the log
# on the host to d6cat's values; cansend's commands are ACKed / NACKed; vcan0
# goes down mid-stream and d6cat recovers; delta6d on the same bus publishes
# on LCM (the guest's loopback), answers a tare and recovers from an outage.
d6_add_guest_test(NAME kernel_interop SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/guest/interop.sh
  BINS $<TARGET_FILE:d6cat> $<TARGET_FILE:delta6-virtual> $<TARGET_FILE:delta6d> $<TARGET_FILE:delta6d-probe>
       /usr/bin/candump /usr/bin/cansend
  ARGS $<TARGET_FILE:delta6d-probe>
  CHECK "${D6_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_interop.py \"$D6_GUEST_OUT\" --dbc ${CMAKE_SOURCE_DIR}/proto/delta6.dbc"
  LABELS integration TIMEOUT 600)

# The LCM side of delta6d in kernel_interop: samples, a tare request, health.
add_executable(delta6d-probe delta6d_probe.cpp)
target_link_libraries(delta6d-probe PRIVATE d6_runtime)
set_target_properties(delta6d-probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")

# The SocketCAN figures of `make bench` (scripts/bench.d/60-socketcan runs it
# in the guest). Not named bench-*: it needs the guest's vcan0.
find_package(Threads REQUIRED)
add_executable(socketcan-bench socketcan_bench.cpp)
target_link_libraries(socketcan-bench PRIVATE d6_can_host Threads::Threads)
set_target_properties(socketcan-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")

# The harness: exit status, arguments, environment, --out, --check, timeout.
# Three boots of shell scripts that do not depend on the build: in the normal
# build only (the ASan build runs the same harness through the tests above).
if(NOT D6_SANITIZE)
  d6_add_script_test(NAME kernel_harness COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/harness_test.sh
    LABELS kernel TIMEOUT 600)
  set_tests_properties(kernel_harness PROPERTIES RESOURCE_LOCK qemu-guest RUN_SERIAL TRUE)
endif()
