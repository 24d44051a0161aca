# The whole simulated bilateral run on one machine through the secured
# d6-server (d6-launch):
#   d6-launch sim/launch/bilateral-dds.yaml --net NET --duration S --out DIR
# The same processes and outputs as bilateral.yaml (both sides on one LCM URL
# with the prefixes L. and F., one recorder (d6-log record, every LCM lane) -> DIR/run.lcmlog, d6-log
# metrics -> DIR/metrics.json), but the teleop leg goes over DDS through
# d6-server (DDS Security on), which emulates the network (--net is the
# server's; the nodes' own network model stays local). The pre: step makes
# the PKI in DIR/pki (scripts/pki); the server writes its session log to
# DIR/sessions/SESSION.lcmlog. The follower's camera is relayed to a headless
# viewer (DIR/video/). Use your own DDS domain with --var domain=N.
vars:
  domain: "7"
  session: "s1"
  pki: "${out}/pki"
  params: "${launch_dir}/../config/params.yaml"
  can_l: "udp:239.255.6.6:7611"
  can_f: "udp:239.255.6.6:7612"
  counts_l: "7621"
  counts_f: "7622"
  arm_l: "7631"
  arm_f: "7632"
  # The recorder takes every channel (~5000 messages/s): a larger socket
  # receive buffer than the default (capped by net.core.rmem_max), so bursts
  # do not overflow it. lcm_url must already carry an option (?ttl=0).
  logger_url: "${lcm_url}&recv_buf_size=4194304"

pre:
  - name: pki
    argv: ["${launch_dir}/../../scripts/pki", --out, "${pki}", --sessions, "${session}"]
  - name: video-dir
    argv: [mkdir, -p, "${out}/video"]

processes:
  - name: server
    argv: ["${bin}/d6-server", --xml, "${pki}/server/cyclone.xml", --domain, "${domain}", --net, "${net}",
           --seed, "${seed}", --storage, "${out}/sessions"]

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

  - name: armd-L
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
    argv: ["${bin}/d6-follower", --teleop, dds, --session, "${session}", --dds-xml, "${pki}/follower.${session}/cyclone.xml",
           --dds-domain, "${domain}", --lcm-url, "${lcm_url}", --set, lcm.prefix=F., --stats, "${out}/stats/d6-follower.json"]
  - name: d6-leader
    after: delta6d-L
    delay_s: 0.5
    argv: ["${bin}/d6-leader", --teleop, dds, --session, "${session}", --dds-xml, "${pki}/leader.${session}/cyclone.xml",
           --dds-domain, "${domain}", --lcm-url, "${lcm_url}", --set, lcm.prefix=L., --stats, "${out}/stats/d6-leader.json"]

  # The follower's camera (the synthetic scene with its pixel timecode) relayed
  # by the server to a headless viewer on the leader's side: the frames it
  # shows go to video/shown.avi, the last one to video/shown.png, its latency
  # figures to video/view.json. SCHED_OTHER: the control processes come first.
  - name: camera
    after: server
    delay_s: 0.5
    argv: ["${bin}/d6-camera", --xml, "${pki}/follower.${session}/cyclone.xml", --session, "${session}",
           --domain, "${domain}", --source, synthetic, --json, "${out}/video/camera.json"]
  - name: view
    after: server
    delay_s: 0.5
    argv: ["${bin}/d6-view", --xml, "${pki}/leader.${session}/cyclone.xml", --session, "${session}",
           --domain, "${domain}", --headless, --out, "${out}/video/shown.avi", --snapshot, "${out}/video/shown.png",
           --json, "${out}/video/view.json"]

post:
  - name: metrics
    argv: ["${bin}/d6-log", metrics, "${out}/run.lcmlog", --out, "${out}/metrics.json", --params, "${params}",
           --leader-prefix, L., --follower-prefix, F.]
