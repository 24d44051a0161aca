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
# PID. The whole bilateral stack in the same namespaces is netns_bilateral.sh.
set -euo pipefail
bin=$(cd "$1" && pwd)
work=$2
duration=${3:-4}
src=$(cd "$(dirname "$0")/../../.." && pwd)
[ "$(id -u)" = 0 ] || { echo "SKIP: network namespaces need root"; exit 77; }
command -v ip >/dev/null || { echo "SKIP: no ip (iproute2)"; exit 77; }
command -v openssl >/dev/null || { echo "SKIP: no openssl for scripts/pki"; exit 77; }
# The namespaces and veths are the launch's own (sim/launch/bilateral-dds-netns.sh
# up/down): the server's namespace does not forward, and `up` fails if a side
# reaches the other.
netns=$src/sim/launch/bilateral-dds-netns.sh
tag=t$(( $$ % 100000 ))
ns_s=d6srv-$tag ns_l=d6lead-$tag ns_f=d6fol-$tag
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  bash "$netns" down "$tag"
}
trap cleanup EXIT
if ! ip netns add "$ns_s" 2>/dev/null; then
  echo "SKIP: cannot create a network namespace here (ip netns add failed)"
  exit 77
fi
bash "$netns" up "$tag" >/dev/null || { echo "FAIL: $netns up $tag"; exit 1; }

rm -rf "$work"
mkdir -p "$work"
"$src/scripts/pki" --out "$work/pki" --sessions s1 --interface d6net --server-interface d6l,d6f \
  --leader-peer 10.231.1.1 --follower-peer 10.231.2.1 --server-peer none >/dev/null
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
