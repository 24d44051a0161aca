# The whole simulated bilateral run on one machine (d6-launch):
#   d6-launch sim/launch/bilateral.yaml --net NET --duration S --out DIR
# Per side: d6sim world -> delta6-virtual (firmware loop) -> udp: CAN bus ->
# delta6d -> LCM -> node -> LCM -> armd --driver sim -> world. Both sides share
# one LCM URL with the channel prefixes L. and F. so that one recorder (d6-log record, every LCM lane)
# records everything (DIR/run.lcmlog); the teleop leg (TELEOP_SETPOINT /
# TELEOP_FEEDBACK, no prefix) goes through the nodes' network model (--net).
# Each side has its own CAN bus (group/port) and its own UDP ports; override
# any of them with --var NAME=VALUE (tests use their own).
#
# --arms emulated (d6-launch): the leader's armd uses the real Lite6 driver
# against lite6-emu (the controller protocol on lite6_host, ports lite6_cmd /
# lite6_report), whose arm is world-L's arm (--world-arm): armd --driver lite6
# -> TCP -> lite6-emu -> the world's arm link -> world-L. The follower is as
# in the default run.
vars:
  params: "${launch_dir}/../config/params.yaml"
  can_l: "udp:239.255.6.6:7611"
  can_f: "udp:239.255.6.6:7612"
  counts_l: "7621"
  counts_f: "7622"
  arm_l: "7631"
  arm_f: "7632"
  lite6_host: "127.0.0.1"
  lite6_cmd: "7641"
  lite6_report: "7642"
  # The recorder takes every channel (~5000 messages/s): a larger socket
  # receive buffer than the default (capped by net.core.rmem_max), so bursts
  # do not overflow it. lcm_url must already carry an option (?ttl=0).
  logger_url: "${lcm_url}&recv_buf_size=4194304"

processes:
  # Priorities (SCHED_FIFO where permitted, else a warning): delta6d 85,
  # armd and the nodes 80, the worlds 70 (their own realtime settings); the
  # virtual sensors stand in for the sensor's MCU: 75; the recorder 20, above
  # everything SCHED_OTHER so that a loaded machine does not drop messages
  # from the log.
  - name: logger
    role: recorder
    rt_priority: 20
    argv: ["${bin}/d6-log", record, --lcm-url, "${logger_url}", "${out}/run.lcmlog"]

  - name: world-L
    after: logger
    delay_s: 0.3
    argv: ["${bin}/d6sim", world, --side, leader, --lcm-url, "${lcm_url}", --set, lcm.prefix=L.,
           --arm-port, "${arm_l}", --counts, "udp:127.0.0.1:${counts_l}", --params, "${params}", "--set", "world.seed=${seed}", --stats, "${out}/stats/world-L.json"]
  - name: world-F
    after: logger
    delay_s: 0.3
    argv: ["${bin}/d6sim", world, --side, follower, --lcm-url, "${lcm_url}", --set, lcm.prefix=F.,
           --arm-port, "${arm_f}", --counts, "udp:127.0.0.1:${counts_f}", --params, "${params}", "--set", "world.seed=${seed}", --stats, "${out}/stats/world-F.json"]

  - name: sensor-L
    after: world-L
    rt_priority: 75
    argv: ["${bin}/delta6-virtual", --can, "${can_l}", --counts, "udp:127.0.0.1:${counts_l}", --quiet]
  - name: sensor-F
    after: world-F
    rt_priority: 75
    argv: ["${bin}/delta6-virtual", --can, "${can_f}", --counts, "udp:127.0.0.1:${counts_f}", --quiet]

  - name: delta6d-L
    after: sensor-L
    delay_s: 0.2
    argv: ["${bin}/delta6d", --can, "${can_l}", --lcm-url, "${lcm_url}", --set, lcm.prefix=L., --stats, "${out}/stats/delta6d-L.json"]
  - name: delta6d-F
    after: sensor-F
    delay_s: 0.2
    argv: ["${bin}/delta6d", --can, "${can_f}", --lcm-url, "${lcm_url}", --set, lcm.prefix=F., --stats, "${out}/stats/delta6d-F.json"]

  - name: lite6-emu-L
    arms: emulated
    after: world-L
    rt_priority: 75          # stands in for the Lite6's controller
    delay_s: 0.2
    argv: ["${bin}/lite6-emu", --bind, "${lite6_host}", --cmd-port, "${lite6_cmd}", --real-port, "${lite6_report}",
           --normal-port, "-1", --rich-port, "-1", --world-arm, "${arm_l}", --params, "${params}",
           --summary, "${out}/stats/lite6-emu-L.txt"]
  - name: armd-L
    arms: emulated
    after: lite6-emu-L
    delay_s: 0.3
    argv: ["${bin}/armd", --driver, lite6, --host, "${lite6_host}", --set, "driver.lite6.cmd_port=${lite6_cmd}",
           --set, "driver.lite6.report_port=${lite6_report}", --lcm-url, "${lcm_url}", --set, lcm.prefix=L.,
           --stats, "${out}/stats/armd-L.json"]
  - name: armd-L
    arms: sim
    after: world-L
    delay_s: 0.2
    argv: ["${bin}/armd", --driver, sim, --sim-port, "${arm_l}", --lcm-url, "${lcm_url}", --set, lcm.prefix=L., --stats, "${out}/stats/armd-L.json"]
  - name: armd-F
    after: world-F
    delay_s: 0.2
    argv: ["${bin}/armd", --driver, sim, --sim-port, "${arm_f}", --lcm-url, "${lcm_url}", --set, lcm.prefix=F., --stats, "${out}/stats/armd-F.json"]

  - name: d6-follower
    after: delta6d-F
    delay_s: 0.5
    argv: ["${bin}/d6-follower", --net, "${net}", --lcm-url, "${lcm_url}", --set, lcm.prefix=F., --stats, "${out}/stats/d6-follower.json"]
  - name: d6-leader
    after: delta6d-L
    delay_s: 0.5
    argv: ["${bin}/d6-leader", --net, "${net}", --lcm-url, "${lcm_url}", --set, lcm.prefix=L., --stats, "${out}/stats/d6-leader.json"]

post:
  - name: metrics
    argv: ["${bin}/d6-log", metrics, "${out}/run.lcmlog", --out, "${out}/metrics.json", --params, "${params}",
           --leader-prefix, L., --follower-prefix, F.]
