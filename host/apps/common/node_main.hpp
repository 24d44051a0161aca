#pragma once
/// @file node_main.hpp
/// The main() of d6-leader and d6-follower, once: options, config, buses,
/// subscriptions, the loop, commands, the teleop leg, health, logs, exit
/// codes. Each binary supplies a Side traits struct:
///
///   struct Side {
///     using Node = ...;            // nodes::LeaderNode / FollowerNode
///     using Inputs = ...;          // nodes::LeaderNodeInputs / FollowerNodeInputs
///     using Params = ...;          // nodes::LeaderNodeParams / FollowerNodeParams
///     using InLcm = ...;           // received teleop LCM type
///     using OutLcm = ...;          // sent teleop LCM type
///     static constexpr const char *kName, *kAbout, *kDefaultsYaml, *kInChannel, *kOutChannel, *kStale;
///     static Params params(const rt::Config &, const CommonSettings &);   // throws rt::ConfigError
///     static void offer(Node &, const InLcm &, int64_t arrival_ns, uint64_t &unrepresentable);
///     static std::optional<OutLcm> produce(Node &, const Inputs &, int64_t now_ns);
///     static bool fresh(const <node output> &);                          // teleop stream fresh
///   };
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "apps/common/dds_leg.hpp"
#include "apps/common/node_app.hpp"
#include "runtime/clock.hpp"
#include "runtime/process.hpp"
#include "runtime/report.hpp"

namespace d6::apps {

template <class Side>
int node_main(int argc, char **argv) {
  CLI::App app{Side::kAbout};
  rt::CommonOptions o;
  rt::add_common_options(app, o);
  std::string net;
  app.add_option("--net", net, "network model of the teleop leg (sets teleop.net)")
      ->check(CLI::IsMember({"local", "good", "fair", "poor"}));
  // The teleop leg over DDS through d6-server (sets teleop.transport / teleop.dds.*).
  std::string transport, session, dds_xml;
  int dds_domain = -1;
  bool insecure = false;
  app.add_option("--teleop", transport, "teleop leg: lcm (teleop.url, --net) or dds (through d6-server)")
      ->check(CLI::IsMember({"lcm", "dds"}));
  app.add_option("--session", session, "DDS session name (sets teleop.dds.session)");
  app.add_option("--dds-xml", dds_xml, "the role's Cyclone XML from scripts/pki (sets teleop.dds.xml)");
  app.add_option("--dds-domain", dds_domain, "DDS domain id (sets teleop.dds.domain)")->check(CLI::Range(0, 230));
  app.add_flag("--insecure", insecure, "DDS without Security: closed lab LAN only (sets teleop.dds.insecure)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    return app.exit(e) == 0 ? rt::kExitOk : rt::kExitUsage;
  }
  rt::Config cfg(std::string(kCommonDefaultsYaml) + Side::kDefaultsYaml);
  CommonSettings s;
  DdsSettings dds;
  typename Side::Params params;
  try {
    rt::load_config(cfg, o);
    if (!net.empty()) cfg.set("teleop.net=" + net);
    if (!transport.empty()) cfg.set("teleop.transport=" + transport);
    if (!session.empty()) cfg.set("teleop.dds.session=" + session);
    if (!dds_xml.empty()) cfg.set("teleop.dds.xml=" + dds_xml);
    if (dds_domain >= 0) cfg.set("teleop.dds.domain=" + std::to_string(dds_domain));
    if (insecure) cfg.set("teleop.dds.insecure=true");
    s = read_common(cfg);
    dds = read_dds(cfg);
    params = Side::params(cfg, s);
  } catch (const rt::ConfigError &e) {
    std::fprintf(stderr, "%s: %s\n", Side::kName, e.what());
    return rt::kExitUsage;
  }
  if (o.print_config) {
    std::printf("%s\n", cfg.dump().c_str());
    return rt::kExitOk;
  }
  rt::init_logging(Side::kName, o.log_level);
  const int stop_fd = rt::install_stop_handlers();
  try {
    typename Side::Node node;
    const control::ParamError pe = node.configure(params);
    if (!pe.ok()) throw std::runtime_error("node parameters: " + pe.message());
    rt::Bus bus(s.lcm_url);
    std::unique_ptr<rt::Bus> own_teleop;
    if (s.teleop_url != s.lcm_url) own_teleop = std::make_unique<rt::Bus>(s.teleop_url);
    rt::Bus &tbus = own_teleop ? *own_teleop : bus;
    LocalInputs inputs(bus, s.prefix, s.timing);
    TeleopLeg<typename Side::OutLcm> leg(tbus, s.teleop_prefix + Side::kOutChannel, s.link);
    uint64_t unrepresentable = 0;  // teleop messages with seq <= 0
    // The teleop leg: LCM through the network model, or DDS through d6-server
    // (then nothing is sent or subscribed on the teleop bus). Either way what
    // arrives goes through Side::offer: the node's validation and watchdog.
    std::unique_ptr<DdsLeg> dleg;
    if (dds.enabled) {
      constexpr bool kLeaderSide = std::is_same_v<typename Side::OutLcm, d6lcm::teleop_setpoint_t>;
      dleg = std::make_unique<DdsLeg>(kLeaderSide ? teleop::Role::kLeader : teleop::Role::kFollower, dds,
                                      s.timing.teleop.timeout_s);
    } else {
      tbus.subscribe<typename Side::InLcm>(s.teleop_prefix + Side::kInChannel,
                                           [&](const typename Side::InLcm &m, const rt::RxMeta &meta) {
                                             Side::offer(node, m, meta.arrival_ns, unrepresentable);
                                           });
    }
    auto poll_dds = [&] {
      if (dleg)
        dleg->template poll<typename Side::InLcm>([&](const typename Side::InLcm &m, int64_t arrival_ns) {
          Side::offer(node, m, arrival_ns, unrepresentable);
        });
    };
    rt::HealthPublisher health(bus, Side::kName, s.prefix + "HEALTH");
    spdlog::info("event=start lcm_url={} prefix=\"{}\" teleop_url={} teleop_prefix=\"{}\" net={} rate_hz={} tele_hz={}{}",
                 s.lcm_url, s.prefix, s.teleop_url, s.teleop_prefix, s.net, s.loop_rate_hz, s.tele_rate_hz,
                 dleg ? " teleop=" + dleg->describe() : std::string(" teleop=lcm"));
    rt::apply_realtime(s.realtime_priority, !o.no_realtime);
    rt::PeriodicLoop loop(static_cast<int64_t>(1e9 / s.loop_rate_hz));
    rt::Histogram command_latency;
    rt::RunReport report(Side::kName);  // --stats: wall and CPU time from here
    nodes::Hold last_hold = nodes::Hold::NoArmState;
    bool last_fresh = false;
    auto in = [&] {
      typename Side::Inputs i;
      i.sensor = inputs.sensor;
      i.arm = inputs.arm;
      i.gripper = inputs.gripper;
      return i;
    };
    auto health_counters = [&] {
      const nodes::NodeCounters &c = node.counters();
      rt::HealthCounters hc;
      hc.received = inputs.counters.received + c.teleop_received;
      hc.lost = inputs.lost();
      hc.invalid = inputs.counters.invalid + c.teleop_invalid + bus.malformed_total() +
                   (own_teleop ? own_teleop->malformed_total() : 0) + unrepresentable + (dleg ? dleg->invalid() : 0);
      hc.late = inputs.counters.late + c.teleop_late + (dleg ? dleg->late() : 0);
      hc.deadline_misses = loop.deadline_misses();
      hc.period_jitter_p99_us = 1e-3 * static_cast<double>(loop.jitter().percentile_ns(0.99));
      return hc;
    };
    LoopHooks hooks;
    hooks.tick = [&](int64_t now) {
      poll_dds();  // the DDS leg has no fd for the loop: what waits is taken before each step
      const auto &out = node.step(in(), now);
      if (out.arm.send) {
        const int64_t t_pub = rt::now_ns();
        bus.publish(s.prefix + "ARM_COMMAND", to_lcm(out.arm, t_pub));
        // Sensor sample (delta6d's receive time) → command published, for commands computed from it.
        if (out.hold == nodes::Hold::None) command_latency.add(t_pub - inputs.sensor.t_ns);
      }
      if (out.gripper.send) bus.publish(s.prefix + "GRIPPER_COMMAND", to_lcm(out.gripper, rt::now_ns()));
      const bool fresh = Side::fresh(out);
      if (out.hold != last_hold) {
        spdlog::info("event=hold from={} to={}", nodes::hold_name(last_hold), nodes::hold_name(out.hold));
        last_hold = out.hold;
      }
      if (out.active && fresh != last_fresh) {
        spdlog::info("event=teleop state={}", fresh ? "fresh" : Side::kStale);
        last_fresh = fresh;
      }
      int8_t st = d6lcm::node_health_t::STATE_OK;
      if (!out.active)
        st = d6lcm::node_health_t::STATE_STARTING;
      else if (out.hold == nodes::Hold::ControllerFault)
        st = d6lcm::node_health_t::STATE_FAULT;
      else if (out.hold != nodes::Hold::None || !fresh)
        st = d6lcm::node_health_t::STATE_DEGRADED;
      health.maybe_publish(now, health_counters(), st,
                           std::string("hold=") + nodes::hold_name(out.hold) + " teleop=" + (fresh ? "fresh" : "stale") +
                               " controller_fault=" + control::fault_name(node.controller().fault()) +
                               latency_text(inputs.sensor_latency, command_latency));
    };
    hooks.tele = [&](int64_t now) {
      if (dleg) {
        poll_dds();
        if (const auto m = Side::produce(node, in(), now)) dleg->send(*m);
        dleg->spin(now);
        return;
      }
      if (const auto m = Side::produce(node, in(), now)) leg.send(*m, now);
    };
    hooks.next_arrival = [&] { return leg.next_arrival_ns(); };
    hooks.flush = [&](int64_t now) { leg.flush(now); };
    std::vector<rt::Bus *> buses{&bus};
    if (own_teleop) buses.push_back(own_teleop.get());
    run_loop(buses, stop_fd, loop, static_cast<int64_t>(1e9 / s.tele_rate_hz), hooks);
    health.maybe_publish(rt::now_ns(), health_counters(), d6lcm::node_health_t::STATE_STOPPING, "stopping", true);
    const nodes::NodeCounters &c = node.counters();
    spdlog::info("event=stop signal={} steps={} commands={} holds={} sensor_invalid={} sensor_stale={} arm_stale={} "
                 "controller_faults={} teleop_received={} teleop_invalid={} teleop_late={} teleop_timeouts={} "
                 "teleop_sent={} teleop_lost={} deadline_misses={} jitter_p99_us={:.0f}{}",
                 rt::stop_signal(), c.steps, c.commands, c.holds, c.sensor_invalid, c.sensor_stale, c.arm_stale,
                 c.controller_faults, c.teleop_received, c.teleop_invalid, c.teleop_late, c.teleop_timeouts,
                 dleg ? dleg->sent() : leg.sent(), dleg ? dleg->write_errors() : leg.lost(), loop.deadline_misses(), 1e-3 * static_cast<double>(loop.jitter().percentile_ns(0.99)),
                 latency_text(inputs.sensor_latency, command_latency));
    if (!o.stats_path.empty()) {
      report.histogram("loop_jitter", loop.jitter());
      report.value("deadline_misses", static_cast<double>(loop.deadline_misses()));
      report.histogram("sample_to_node", inputs.sensor_latency);
      report.histogram("sample_to_command", command_latency);
      report.value("holds", static_cast<double>(c.holds));
      report.value("steps", static_cast<double>(c.steps));
      if (!report.write(o.stats_path)) spdlog::warn("event=stats reason=\"cannot write {}\"", o.stats_path);
    }
  } catch (const std::exception &e) {
    spdlog::error("event=failure reason=\"{}\"", e.what());
    return rt::kExitFailure;
  }
  return rt::kExitOk;
}

}  // namespace d6::apps
