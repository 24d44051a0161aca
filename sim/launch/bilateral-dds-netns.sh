#!/usr/bin/env bash
# The three hosts of sim/launch/bilateral-dds-netns.yaml as network
# namespaces (root only):
#
#   bilateral-dds-netns.sh up TAG     make d6srv-TAG, d6lead-TAG, d6fol-TAG
#   bilateral-dds-netns.sh down TAG   remove them (and their veth pairs)
#
#   d6lead-TAG  d6net 10.231.1.2/30 ── d6l 10.231.1.1/30  d6srv-TAG
#   d6fol-TAG   d6net 10.231.2.2/30 ── d6f 10.231.2.1/30  (d6-server on both)
#
# The server's namespace does not forward, so a side reaches the server only,
# never the other side (as two robots behind NAT). Each side's lo carries its
# own LCM bus and udp: CAN bus (a multicast route on lo, as scripts/setup adds
# on the host). `up` first removes what an earlier run of the same TAG left.
set -euo pipefail
cmd=${1:-}
case "$cmd" in
  up|down)
    tag=${2:?TAG}
    [[ "$tag" =~ ^[a-z0-9]{1,8}$ ]] || { echo "netns: TAG must be 1-8 of [a-z0-9]" >&2; exit 2; }
    ns_s=d6srv-$tag ns_l=d6lead-$tag ns_f=d6fol-$tag
    for n in "$ns_s" "$ns_l" "$ns_f"; do ip netns del "$n" 2>/dev/null || true; done
    [ "$cmd" = down ] && exit 0
    [ "$(id -u)" = 0 ] || { echo "netns: network namespaces need root" >&2; exit 1; }
    ip netns add "$ns_s"
    ip netns add "$ns_l"
    ip netns add "$ns_f"
    ip link add "v3l$tag" type veth peer name "v3sl$tag"
    ip link add "v3f$tag" type veth peer name "v3sf$tag"
    ip link set "v3l$tag" netns "$ns_l" name d6net
    ip link set "v3f$tag" netns "$ns_f" name d6net
    ip link set "v3sl$tag" netns "$ns_s" name d6l
    ip link set "v3sf$tag" netns "$ns_s" name d6f
    ip -n "$ns_s" addr add 10.231.1.1/30 dev d6l
    ip -n "$ns_s" addr add 10.231.2.1/30 dev d6f
    ip -n "$ns_l" addr add 10.231.1.2/30 dev d6net
    ip -n "$ns_f" addr add 10.231.2.2/30 dev d6net
    for n in "$ns_s" "$ns_l" "$ns_f"; do ip -n "$n" link set lo up; done
    ip -n "$ns_s" link set d6l up
    ip -n "$ns_s" link set d6f up
    ip -n "$ns_l" link set d6net up
    ip -n "$ns_f" link set d6net up
    ip -n "$ns_l" route add default via 10.231.1.1
    ip -n "$ns_f" route add default via 10.231.2.1
    for n in "$ns_l" "$ns_f"; do ip -n "$n" route add 239.0.0.0/8 dev lo src 127.0.0.1; done
    ip netns exec "$ns_s" sysctl -qw net.ipv4.ip_forward=0
    if ip netns exec "$ns_l" ping -c1 -W1 10.231.2.2 >/dev/null 2>&1; then
      echo "netns: the leader's namespace reaches the follower's" >&2
      exit 1
    fi
    echo "netns: $ns_s $ns_l $ns_f up"
    ;;
  *) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 2 ;;
esac
