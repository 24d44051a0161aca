# Guest side of kernel_virtual_sensor: the virtual sensor's end-to-end test
# (tests/integration/virtual-sensor) on the real bus: delta6-virtual and the
# sensor client on socketcan:vcan0 (CAN FD: the test switches to the FD
# layout part way, so it needs the FD interface).
# $1: test-virtual-sensor; delta6-virtual is found through $D6_BIN_DIR.
"$1" socketcan:vcan0
