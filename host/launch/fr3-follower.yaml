# The follower's robot PC with the real arm: a Franka FR3 (FCI) with its Hand
# and the follower's Delta6 on a CAN interface.
#   d6-launch host/launch/fr3-follower.yaml --out DIR [--var arm_host=ADDR] [--var can=socketcan:can0]
#            [--var teleop_url=URL]
# delta6d (the sensor on ${can}) -> LCM -> d6-follower -> LCM -> armd --driver fr3
# -> the robot's FCI at ${arm_host} (TCP 1337 + the 1 kHz UDP exchange; the
# Hand on TCP 1338). FCI must be activated in the robot's Desk first. One LCM
# bus on this host without channel prefix; the teleop leg to the leader's PC
# over ${teleop_url} (the same URL as the leader's launch file). d6-log record
# records this host's bus to OUT/follower.lcmlog; --stats reports go to
# OUT/stats/. The same processes as systemd units: host/systemd.
vars:
  lcm_url: "udpm://239.255.76.67:7680?ttl=0"
  teleop_url: "udpm://239.255.76.67:7690?ttl=1"
  can: "socketcan:can0"
  arm_host: "172.16.0.2"

processes:
  - name: logger
    role: recorder
    argv: ["${bin}/d6-log", record, --lcm-url, "${lcm_url}", "${out}/follower.lcmlog"]
  - name: delta6d
    after: logger
    delay_s: 0.3
    argv: ["${bin}/delta6d", --can, "${can}", --lcm-url, "${lcm_url}", --stats, "${out}/stats/delta6d.json"]
  - name: armd
    after: logger
    delay_s: 0.3
    argv: ["${bin}/armd", --driver, fr3, --host, "${arm_host}", --lcm-url, "${lcm_url}",
           --stats, "${out}/stats/armd.json"]
  - name: d6-follower
    after: delta6d
    delay_s: 0.5
    argv: ["${bin}/d6-follower", --net, "${net}", --lcm-url, "${lcm_url}", --set, "teleop.url=${teleop_url}",
           --stats, "${out}/stats/d6-follower.json"]
