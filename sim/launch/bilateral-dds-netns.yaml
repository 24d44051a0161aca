# The simulated bilateral run across three "hosts" (network namespaces, root
# only), through the secured d6-server (d6-launch):
#   sudo d6-launch sim/launch/bilateral-dds-netns.yaml --net NET --duration S --out DIR [--var tag=T]
# The pre: steps make the namespaces d6srv-T, d6lead-T and d6fol-T joined by
# veth pairs (bilateral-dds-netns.sh up; the server's namespace does not
# forward: each side reaches only the server) and the PKI whose Cyclone XML
# points each side at its server address. Each side's world, delta6-virtual,
# delta6d, armd, node and recorder (d6-log record) run in its namespace, on its own lo (LCM
# and the udp: CAN bus never leave it); d6-server runs in the third and
# emulates the network (--net). After a clean stop the two sides' logs are
# merged into DIR/run.lcmlog (by time: the namespaces share the clock), then
# d6-log metrics -> DIR/metrics.json as for bilateral.yaml, and the
# namespaces are removed (after a failed run: bilateral-dds-netns.sh down T).
# Outputs: DIR/leader.lcmlog, DIR/follower.lcmlog, DIR/run.lcmlog,
# DIR/metrics.json, DIR/sessions/SESSION.lcmlog (the server's), DIR/stats/.
vars:
  tag: "b1"
  domain: "0"
  session: "s1"
  pki: "${out}/pki"
  params: "${launch_dir}/../config/params.yaml"
  netns: "${launch_dir}/bilateral-dds-netns.sh"
  can: "udp:239.255.6.6:7611"
  counts: "7621"
  arm: "7631"
  logger_url: "${lcm_url}&recv_buf_size=4194304"

pre:
  - name: netns-up
    argv: [bash, "${netns}", up, "${tag}"]
  - name: pki
    argv: ["${launch_dir}/../../scripts/pki", --out, "${pki}", --sessions, "${session}", --interface, d6net,
           --server-interface, "d6l,d6f", --leader-peer, 10.231.1.1, --follower-peer, 10.231.2.1, --server-peer, none]

processes:
  - name: server
    argv: [ip, netns, exec, "d6srv-${tag}", "${bin}/d6-server", --xml, "${pki}/server/cyclone.xml", --domain, "${domain}",
           --net, "${net}", --seed, "${seed}", --storage, "${out}/sessions"]

  - name: logger-L
    role: recorder
    rt_priority: 20
    argv: [ip, netns, exec, "d6lead-${tag}", "${bin}/d6-log", record, --lcm-url, "${logger_url}", "${out}/leader.lcmlog"]
  - name: logger-F
    role: recorder
    rt_priority: 20
    argv: [ip, netns, exec, "d6fol-${tag}", "${bin}/d6-log", record, --lcm-url, "${logger_url}", "${out}/follower.lcmlog"]

  - name: world-L
    after: logger-L
    delay_s: 0.3
    argv: [ip, netns, exec, "d6lead-${tag}", "${bin}/d6sim", world, --side, leader, --lcm-url, "${lcm_url}", --set, lcm.prefix=L.,
           --arm-port, "${arm}", --counts, "udp:127.0.0.1:${counts}", --params, "${params}", --set, "world.seed=${seed}",
           --stats, "${out}/stats/world-L.json"]
  - name: world-F
    after: logger-F
    delay_s: 0.3
    argv: [ip, netns, exec, "d6fol-${tag}", "${bin}/d6sim", world, --side, follower, --lcm-url, "${lcm_url}", --set, lcm.prefix=F.,
           --arm-port, "${arm}", --counts, "udp:127.0.0.1:${counts}", --params, "${params}", --set, "world.seed=${seed}",
           --stats, "${out}/stats/world-F.json"]

  - name: sensor-L
    after: world-L
    rt_priority: 75
    argv: [ip, netns, exec, "d6lead-${tag}", "${bin}/delta6-virtual", --can, "${can}", --counts, "udp:127.0.0.1:${counts}", --quiet]
  - name: sensor-F
    after: world-F
    rt_priority: 75
    argv: [ip, netns, exec, "d6fol-${tag}", "${bin}/delta6-virtual", --can, "${can}", --counts, "udp:127.0.0.1:${counts}", --quiet]

  - name: delta6d-L
    after: sensor-L
    delay_s: 0.2
    argv: [ip, netns, exec, "d6lead-${tag}", "${bin}/delta6d", --can, "${can}", --lcm-url, "${lcm_url}", --set, lcm.prefix=L.,
           --stats, "${out}/stats/delta6d-L.json"]
  - name: delta6d-F
    after: sensor-F
    delay_s: 0.2
    argv: [ip, netns, exec, "d6fol-${tag}", "${bin}/delta6d", --can, "${can}", --lcm-url, "${lcm_url}", --set, lcm.prefix=F.,
           --stats, "${out}/stats/delta6d-F.json"]

  - name: armd-L
    after: world-L
    delay_s: 0.2
    argv: [ip, netns, exec, "d6lead-${tag}", "${bin}/armd", --driver, sim, --sim-port, "${arm}", --lcm-url, "${lcm_url}",
           --set, lcm.prefix=L., --stats, "${out}/stats/armd-L.json"]
  - name: armd-F
    after: world-F
    delay_s: 0.2
    argv: [ip, netns, exec, "d6fol-${tag}", "${bin}/armd", --driver, sim, --sim-port, "${arm}", --lcm-url, "${lcm_url}",
           --set, lcm.prefix=F., --stats, "${out}/stats/armd-F.json"]

  - name: d6-follower
    after: delta6d-F
    delay_s: 0.5
    argv: [ip, netns, exec, "d6fol-${tag}", "${bin}/d6-follower", --teleop, dds, --session, "${session}",
           --dds-xml, "${pki}/follower.${session}/cyclone.xml", --dds-domain, "${domain}", --lcm-url, "${lcm_url}",
           --set, lcm.prefix=F., --stats, "${out}/stats/d6-follower.json"]
  - name: d6-leader
    after: delta6d-L
    delay_s: 0.5
    argv: [ip, netns, exec, "d6lead-${tag}", "${bin}/d6-leader", --teleop, dds, --session, "${session}",
           --dds-xml, "${pki}/leader.${session}/cyclone.xml", --dds-domain, "${domain}", --lcm-url, "${lcm_url}",
           --set, lcm.prefix=L., --stats, "${out}/stats/d6-leader.json"]

post:
  - name: merge
    argv: ["${bin}/d6-log", merge, --out, "${out}/run.lcmlog", "${out}/leader.lcmlog", "${out}/follower.lcmlog"]
  - name: metrics
    argv: ["${bin}/d6-log", metrics, "${out}/run.lcmlog", --out, "${out}/metrics.json", --params, "${params}",
           --leader-prefix, L., --follower-prefix, F.]
  - name: netns-down
    argv: [bash, "${netns}", down, "${tag}"]
