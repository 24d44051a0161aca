# The leader's robot PC with the real arm: a UFactory Lite6 and the leader's
# Delta6 on a CAN interface.
#   d6-launch host/launch/lite6-leader.yaml --out DIR [--var arm_host=ADDR] [--var can=socketcan:can0]
#            [--var teleop_url=URL]
# delta6d (the sensor on ${can}) -> LCM -> d6-leader -> LCM -> armd --driver lite6
# -> the controller at ${arm_host} (commands on 502, the real-time report on
# 30003). One LCM bus on this host without channel prefix (nothing leaves the
# host: ttl=0); the teleop leg to the follower's PC goes over ${teleop_url},
# which must reach that PC (a udpm URL with ttl=1 on the robots' network, as
# the follower's launch file). d6-log record records this host's bus to
# OUT/leader.lcmlog; --stats reports go to OUT/stats/. The same processes as
# systemd units: host/systemd.
vars:
  lcm_url: "udpm://239.255.76.67:7667?ttl=0"
  teleop_url: "udpm://239.255.76.67:7690?ttl=1"
  can: "socketcan:can0"
  arm_host: "192.168.1.185"

processes:
  - name: logger
    role: recorder
    argv: ["${bin}/d6-log", record, --lcm-url, "${lcm_url}", "${out}/leader.lcmlog"]
  - name: delta6d
    after: logger
    delay_s: 0.3
    argv: ["${bin}/delta6d", --can, "${can}", --lcm-url, "${lcm_url}", --stats, "${out}/stats/delta6d.json"]
  - name: armd
    after: logger
    delay_s: 0.3
    argv: ["${bin}/armd", --driver, lite6, --host, "${arm_host}", --lcm-url, "${lcm_url}",
           --stats, "${out}/stats/armd.json"]
  - name: d6-leader
    after: delta6d
    delay_s: 0.5
    argv: ["${bin}/d6-leader", --net, "${net}", --lcm-url, "${lcm_url}", --set, "teleop.url=${teleop_url}",
           --stats, "${out}/stats/d6-leader.json"]
