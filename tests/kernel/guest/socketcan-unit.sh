# Guest side of test_can_socketcan: the SocketCAN unit test on the FD
# interface vcan0 (MTU 72) and on the classic-only vcan1 (MTU 16).
# $1: the test executable.
test=$1
rc=0
for ifc in vcan0 vcan1; do
  echo "== test_can_socketcan on $ifc (MTU $(cat /sys/class/net/$ifc/mtu)) =="
  D6_SOCKETCAN_IF=$ifc "$test"
  r=$?
  echo "== $ifc: exit $r =="
  [ $r -eq 0 ] || rc=1
done
exit $rc
