#!/usr/bin/env bash
# Three network namespaces joined by veth pairs: d6-server alone in one, a
# leader side and a follower side (d6-teleop-peer) in the others, as the
# server and two robot hosts behind NAT. The server namespace does not
# forward, so the sides can reach the server only, never each other.
#
#   netns.sh BIN_DIR WORKDIR [DURATION_S]
#
#   leader ns  d6net 10.231.1.2/30 ── d6l 10.231.1.1/30  server ns
#   follower ns d6net 10.231.2.2/30 ── d6f 10.231.2.1/30 (d6-server on both)
#
# Needs root and `ip netns`; where namespaces can't be made it exits 77 and
# says why. It removes the namespaces it made and stops what it started by
# PID. The lead extends it to the full bilateral stack per side (world,
# virtual sensor, delta6d, armd, node) by starting those in each side's ns.
set -euo pipefail
bin=$(cd "$1" && pwd)
work=$2
duration=${3:-4}
src=$(cd "$(dirname "$0")/../../.." && pwd)
[ "$(id -u)" = 0 ] || { echo "SKIP: network namespaces need root"; exit 77; }
command -v ip >/dev/null || { echo "SKIP: no ip (iproute2)"; exit 77; }
command -v openssl >/dev/null || { echo "SKIP: no openssl for scripts/pki"; exit 77; }
tag=$(( $$ % 100000 ))
ns_s=d6srv-$tag ns_l=d6lead-$tag ns_f=d6fol-$tag
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  for n in "$ns_s" "$ns_l" "$ns_f"; do ip netns del "$n" 2>/dev/null || true; done
}
trap cleanup EXIT
if ! ip netns add "$ns_s" 2>/dev/null; then
  echo "SKIP: cannot create a network namespace here (ip netns add failed)"
  exit 77
fi
ip netns add "$ns_l"
ip netns add "$ns_f"
ip link add "vl$tag" type veth peer name "vsl$tag"
ip link add "vf$tag" type veth peer name "vsf$tag"
ip link set "vl$tag" netns "$ns_l" name d6net
ip link set "vf$tag" netns "$ns_f" name d6net
ip link set "vsl$tag" netns "$ns_s" name d6l
ip link set "vsf$tag" netns "$ns_s" name d6f
ip -n "$ns_s" addr add 10.231.1.1/30 dev d6l
ip -n "$ns_s" addr add 10.231.2.1/30 dev d6f
ip -n "$ns_l" addr add 10.231.1.2/30 dev d6net
ip -n "$ns_f" addr add 10.231.2.2/30 dev d6net
for n in "$ns_s" "$ns_l" "$ns_f"; do ip -n "$n" link set lo up; done
ip -n "$ns_s" link set d6l up
ip -n "$ns_s" link set d6f up
ip -n "$ns_l" link set d6net up
ip -n "$ns_f" link set d6net up
# Each side's default route is its server address (the server advertises
# both of its addresses); the server does not forward between the sides.
ip -n "$ns_l" route add default via 10.231.1.1
ip -n "$ns_f" route add default via 10.231.2.1
ip netns exec "$ns_s" sysctl -qw net.ipv4.ip_forward=0

rm -rf "$work"
mkdir -p "$work"
"$src/scripts/pki" --out "$work/pki" --sessions s1 --interface d6net --server-interface d6l,d6f \
  --leader-peer 10.231.1.1 --follower-peer 10.231.2.1 --server-peer none >/dev/null
# The sides can't reach each other (no forwarding in the server's namespace).
if ip netns exec "$ns_l" ping -c1 -W1 10.231.2.2 >/dev/null 2>&1; then
  echo "FAIL: the leader's namespace reaches the follower's"
  exit 1
fi
ip netns exec "$ns_s" "$bin/d6-server" --xml "$work/pki/server/cyclone.xml" --domain 0 --no-realtime \
  --storage "$work/sessions" >"$work/server.log" 2>&1 &
pids+=($!)
ip netns exec "$ns_l" "$bin/d6-teleop-peer" --role leader --xml "$work/pki/leader.s1/cyclone.xml" \
  --duration "$duration" --wait-paired 30 --json "$work/leader.json" >"$work/leader.log" 2>&1 &
lp=$!
pids+=($lp)
ip netns exec "$ns_f" "$bin/d6-teleop-peer" --role follower --xml "$work/pki/follower.s1/cyclone.xml" \
  --duration "$duration" --wait-paired 30 --json "$work/follower.json" >"$work/follower.log" 2>&1 &
fp=$!
pids+=($fp)
rc=0
timeout_s=$(( duration + 40 ))
for p in $lp $fp; do
  for _ in $(seq $(( timeout_s * 10 ))); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$p" 2>/dev/null; then echo "FAIL: a side did not finish within ${timeout_s} s"; rc=1; fi
done
[ $rc = 0 ] || { tail -5 "$work"/*.log; exit 1; }
python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
L, F = (json.load(open(f"{w}/{n}.json")) for n in ("leader", "follower"))
ok = (L["paired_after_s"] >= 0 and F["paired_after_s"] >= 0
      and F["rx"]["accepted"] >= 0.9 * L["sent"] and L["rx"]["accepted"] >= 0.9 * F["sent"])
print(f"leader sent {L['sent']}, follower accepted {F['rx']['accepted']} "
      f"(p50 {F['raw'].get('delay_p50_us', 0):.0f} us); follower sent {F['sent']}, leader accepted {L['rx']['accepted']}")
print("PASS" if ok else "FAIL: the streams did not cross the server")
sys.exit(0 if ok else 1)
PY
