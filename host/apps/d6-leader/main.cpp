// d6-leader: the leader side's application node. The admittance loop
// (host/nodes LeaderNode) at f_admt on the latest DELTA6_SAMPLE / ARM_STATE /
// GRIPPER_STATE of its host bus, publishing ARM_COMMAND and GRIPPER_COMMAND
// (force reference ς̂); TELEOP_SETPOINT out at f_tele through the network
// model, TELEOP_FEEDBACK in (validated, held, watchdog).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <memory>

#include "apps/common/node_app.hpp"
#include "nodes/leader.hpp"
#include "runtime/clock.hpp"
#include "runtime/process.hpp"

using namespace d6;

static const char *const kLeaderDefaultsYaml = R"(
leader:
  B: [60, 60, 100, 0.3, 0.3, 0.2]        # B^L, N*s/m and N*m*s/rad (Table II)
  max_twist: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]  # admittance twist clamp, m/s and rad/s
  notch:
    enabled: true
    f0_hz: 1.0                            # Table II: 1 Hz / 1.2 / 0.27, all axes
    kappa: 1.2
    lambda: 0.27
  max_render_wrench: [10, 10, 10, 0.25, 0.25, 0.25]  # rendered reference saturation, N and N*m
  max_input_wrench: [60, 60, 60, 2, 2, 2]            # hand wrench beyond this: a sensor fault
  max_feedback_wrench: [60, 60, 60, 2, 2, 2]         # received W^F_ext beyond this: invalid
  gripper_max_force_n: 20                            # largest force reference rendered on the handle
delta6:
  k_s_nm_per_rad: 0.64                  # Table II
  variant: original                     # original | double-springs-roll-pitch
)";

static std::string defaults() { return std::string(apps::kCommonDefaultsYaml) + kLeaderDefaultsYaml; }

static nodes::LeaderNodeParams leader_params(const rt::Config &c, const apps::CommonSettings &s) {
  nodes::LeaderNodeParams p;
  p.timing = s.timing;
  p.controller.admittance.damping = apps::vec6_key(c, "leader.B");
  p.controller.admittance.max_twist = apps::vec6_key(c, "leader.max_twist");
  p.controller.notch.sample_rate_hz = s.loop_rate_hz;
  p.controller.notch.f0_hz = geometry::Vec6::Constant(apps::num_key(c, "leader.notch.f0_hz", 1e-3, 0.45 * s.loop_rate_hz));
  p.controller.notch.kappa = geometry::Vec6::Constant(apps::num_key(c, "leader.notch.kappa", 1e-6, 1e6));
  p.controller.notch.lambda = geometry::Vec6::Constant(
      c.flag("leader.notch.enabled") ? apps::num_key(c, "leader.notch.lambda", 0, 1) : 0.0);
  p.controller.render.max_render_wrench = apps::vec6_key(c, "leader.max_render_wrench");
  p.controller.max_input_wrench = apps::vec6_key(c, "leader.max_input_wrench");
  p.max_feedback_wrench = apps::vec6_key(c, "leader.max_feedback_wrench");
  p.gripper_max_force_n = apps::num_key(c, "leader.gripper_max_force_n", 1e-6, 1e4);
  d6_params_default(&p.controller.render.delta6);
  p.controller.render.delta6.k_s_nm_per_rad = apps::num_key(c, "delta6.k_s_nm_per_rad", 1e-6, 1e3);
  const std::string v = c.choice("delta6.variant", {"original", "double-springs-roll-pitch"});
  if (d6_variant_from_name(v.c_str(), &p.controller.render.delta6.variant) != D6_OK)
    throw rt::ConfigError("delta6.variant: unknown variant '" + v + "'");
  const control::ParamError e = p.validate();
  if (!e.ok()) throw rt::ConfigError("leader parameters: " + e.message());
  return p;
}

int main(int argc, char **argv) {
  CLI::App app{
      "d6-leader: the leader's admittance node. Runs the Delta6 admittance loop at loop.rate_hz on the latest\n"
      "<prefix>DELTA6_SAMPLE, ARM_STATE and GRIPPER_STATE, publishes ARM_COMMAND and GRIPPER_COMMAND (the\n"
      "handle's force reference), sends TELEOP_SETPOINT at teleop.rate_hz through the network model and\n"
      "renders the follower's TELEOP_FEEDBACK. Exit: 0 stopped, 1 run-time failure, 2 usage/config error."};
  rt::CommonOptions o;
  rt::add_common_options(app, o);
  std::string net;
  app.add_option("--net", net, "network model of the teleop leg (sets teleop.net)")
      ->check(CLI::IsMember({"local", "good", "fair", "poor"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    return app.exit(e) == 0 ? 0 : rt::kExitUsage;
  }
  rt::Config cfg(defaults());
  apps::CommonSettings s;
  nodes::LeaderNodeParams lp;
  try {
    rt::load_config(cfg, o);
    if (!net.empty()) cfg.set("teleop.net=" + net);
    s = apps::read_common(cfg);
    lp = leader_params(cfg, s);
  } catch (const rt::ConfigError &e) {
    std::fprintf(stderr, "d6-leader: %s\n", e.what());
    return rt::kExitUsage;
  }
  if (o.print_config) {
    std::fputs(cfg.dump().c_str(), stdout);
    std::fputs("\n", stdout);
    return rt::kExitOk;
  }
  rt::init_logging("d6-leader", o.log_level);
  const int stop_fd = rt::install_stop_handlers();
  try {
    nodes::LeaderNode node;
    const control::ParamError pe = node.configure(lp);
    if (!pe.ok()) throw std::runtime_error("leader node: " + pe.message());
    rt::Bus bus(s.lcm_url);
    std::unique_ptr<rt::Bus> own_teleop;
    if (s.teleop_url != s.lcm_url) own_teleop = std::make_unique<rt::Bus>(s.teleop_url);
    rt::Bus &tbus = own_teleop ? *own_teleop : bus;
    apps::LocalInputs inputs(bus, s.prefix, s.timing);
    apps::TeleopLeg<d6lcm::teleop_setpoint_t> leg(tbus, s.teleop_prefix + "TELEOP_SETPOINT", s.link);
    uint64_t malformed_teleop_seq = 0;
    tbus.subscribe<d6lcm::teleop_feedback_t>(
        s.teleop_prefix + "TELEOP_FEEDBACK", [&](const d6lcm::teleop_feedback_t &m, const rt::RxMeta &meta) {
          nodes::TeleopFeedback f;
          if (!apps::from_lcm(m, f)) {
            ++malformed_teleop_seq;
            return;
          }
          node.offer_feedback(f, meta.arrival_ns);
        });
    rt::HealthPublisher health(bus, "d6-leader", s.prefix + "HEALTH");
    spdlog::info("event=start lcm_url={} prefix=\"{}\" teleop_url={} net={} rate_hz={} tele_hz={}", s.lcm_url,
                 s.prefix, s.teleop_url, s.net, s.loop_rate_hz, s.tele_rate_hz);
    rt::apply_realtime(s.realtime_priority, !o.no_realtime);
    rt::PeriodicLoop loop(static_cast<int64_t>(1e9 / s.loop_rate_hz));
    nodes::Hold last_hold = nodes::Hold::NoArmState;
    bool last_fresh = false;
    auto in = [&] {
      nodes::LeaderNodeInputs i;
      i.sensor = inputs.sensor;
      i.arm = inputs.arm;
      i.gripper = inputs.gripper;
      return i;
    };
    apps::LoopHooks hooks;
    hooks.tick = [&](int64_t now) {
      const nodes::LeaderNodeOutput &out = node.step(in(), now);
      if (out.arm.send) bus.publish(s.prefix + "ARM_COMMAND", apps::to_lcm(out.arm, rt::now_ns()));
      if (out.gripper.send) bus.publish(s.prefix + "GRIPPER_COMMAND", apps::to_lcm(out.gripper, rt::now_ns()));
      if (out.hold != last_hold) {
        spdlog::info("event=hold from={} to={}", nodes::hold_name(last_hold), nodes::hold_name(out.hold));
        last_hold = out.hold;
      }
      if (out.active && out.reference_fresh != last_fresh) {
        spdlog::info("event=teleop state={}", out.reference_fresh ? "fresh" : "stale (reference zeroed)");
        last_fresh = out.reference_fresh;
      }
      const nodes::NodeCounters &c = node.counters();
      rt::HealthCounters hc;
      hc.received = inputs.counters.received + c.teleop_received;
      hc.lost = inputs.lost();
      hc.invalid = inputs.counters.invalid + c.teleop_invalid + bus.malformed_total() +
                   (own_teleop ? own_teleop->malformed_total() : 0) + malformed_teleop_seq;
      hc.late = inputs.counters.late + c.teleop_late;
      hc.deadline_misses = loop.deadline_misses();
      hc.period_jitter_p99_us = 1e-3 * static_cast<double>(loop.jitter().percentile_ns(0.99));
      int8_t st = d6lcm::node_health_t::STATE_OK;
      if (!out.active) st = d6lcm::node_health_t::STATE_STARTING;
      else if (out.hold == nodes::Hold::ControllerFault) st = d6lcm::node_health_t::STATE_FAULT;
      else if (out.hold != nodes::Hold::None || !out.reference_fresh) st = d6lcm::node_health_t::STATE_DEGRADED;
      health.maybe_publish(now, hc, st,
                           std::string("hold=") + nodes::hold_name(out.hold) +
                               " teleop=" + (out.reference_fresh ? "fresh" : "stale") +
                               " controller_fault=" + control::fault_name(node.controller().fault()));
    };
    hooks.tele = [&](int64_t now) {
      if (const auto m = node.setpoint(in(), now)) leg.send(apps::to_lcm(*m), now);
    };
    hooks.next_arrival = [&] { return leg.next_arrival_ns(); };
    hooks.flush = [&](int64_t now) { leg.flush(now); };
    std::vector<rt::Bus *> buses{&bus};
    if (own_teleop) buses.push_back(own_teleop.get());
    apps::run_loop(buses, stop_fd, loop, static_cast<int64_t>(1e9 / s.tele_rate_hz), hooks);
    const nodes::NodeCounters &c = node.counters();
    spdlog::info("event=stop signal={} steps={} commands={} holds={} sensor_invalid={} sensor_stale={} arm_stale={} "
                 "teleop_received={} teleop_invalid={} teleop_late={} teleop_timeouts={} setpoints_sent={} lost={}",
                 rt::stop_signal(), c.steps, c.commands, c.holds, c.sensor_invalid, c.sensor_stale, c.arm_stale,
                 c.teleop_received, c.teleop_invalid, c.teleop_late, c.teleop_timeouts, leg.sent(), leg.lost());
  } catch (const std::exception &e) {
    spdlog::error("event=failure reason=\"{}\"", e.what());
    return rt::kExitFailure;
  }
  return rt::kExitOk;
}
