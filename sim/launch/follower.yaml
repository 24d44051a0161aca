# One side of the simulated bilateral set-up (follower), as its own "robot PC":
#   d6-launch sim/launch/follower.yaml --net NET --out DIR
# d6sim world --side follower -> delta6-virtual -> udp: CAN bus -> delta6d -> LCM
# -> d6-follower -> LCM -> armd --driver sim -> world, on this side's own LCM bus
# (no channel prefix, as on a real robot host). The teleop leg goes over
# ${teleop_url}, which the leader side's launch file shares. Run
# sim/launch/leader.yaml beside it for a bilateral run in two launches;
# sim/launch/bilateral.yaml does both in one (one bus, prefixes L./F.).
vars:
  lcm_url: "udpm://239.255.76.67:7680?ttl=0"   # this side's bus (--lcm-url overrides)
  teleop_url: "udpm://239.255.76.67:7690?ttl=0"  # shared with the leader side
  params: "${launch_dir}/../config/params.yaml"
  can: "udp:239.255.6.6:7614"
  counts: "7624"
  arm: "7634"

processes:
  - name: logger
    rt_priority: 20          # the recorder above everything SCHED_OTHER (no drops when loaded)
    role: recorder
    argv: ["${bin}/d6-log", record, --lcm-url, "${lcm_url}", "${out}/follower.lcmlog"]
  - name: world
    after: logger
    delay_s: 0.3
    argv: ["${bin}/d6sim", world, --side, follower, --lcm-url, "${lcm_url}", --arm-port, "${arm}",
           --counts, "udp:127.0.0.1:${counts}", --params, "${params}", --set, "world.seed=${seed}"]
  - name: sensor
    after: world
    rt_priority: 75          # stands in for the sensor's MCU
    argv: ["${bin}/delta6-virtual", --can, "${can}", --counts, "udp:127.0.0.1:${counts}", --quiet]
  - name: delta6d
    after: sensor
    delay_s: 0.2
    argv: ["${bin}/delta6d", --can, "${can}", --lcm-url, "${lcm_url}"]
  - name: armd
    after: world
    delay_s: 0.2
    argv: ["${bin}/armd", --driver, sim, --sim-port, "${arm}", --lcm-url, "${lcm_url}"]
  - name: d6-follower
    after: delta6d
    delay_s: 0.5
    argv: ["${bin}/d6-follower", --net, "${net}", --lcm-url, "${lcm_url}", --set, "teleop.url=${teleop_url}"]
