# Guest side of scripts/bench.d/60-socketcan: the SocketCAN figures on vcan0.
# $1: socketcan-bench, $2: delta6-virtual.
"$1" --virtual "$2" --if vcan0 --seconds 3
