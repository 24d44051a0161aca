// d6-follower: the follower side's application node. The impedance loop
// (host/nodes FollowerNode) at f_impd on the latest DELTA6_SAMPLE / ARM_STATE /
// GRIPPER_STATE of its host bus, publishing ARM_COMMAND and GRIPPER_COMMAND
// (position reference δ̂); TELEOP_SETPOINT in (validated, held, watchdog),
// TELEOP_FEEDBACK out at f_tele through the network model.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <memory>

#include "apps/common/node_app.hpp"
#include "nodes/follower.hpp"
#include "runtime/clock.hpp"
#include "runtime/process.hpp"

using namespace d6;

static const char *const kFollowerDefaultsYaml = R"(
follower:
  K: [300, 300, 500, 2.4, 2.4, 1.2]     # K^F, N/m and N*m/rad (Table II)
  B: [2, 2, 3, 0.2, 0.2, 0.1]           # B^F, N*s/m and N*m*s/rad (Table II)
  tau_v_s: 0.03                         # velocity low-pass (Table II)
  damping_on: velocity                  # velocity (eq. 5) | velocity_error
  kp: [0.1, 0.1, 0.25, 20, 20, 40]      # k_p per step, mm/N and mrad/(N*m) (Table II)
  ki: [0.01, 0.01, 0.02, 5, 5, 10]      # k_i, mm/(N*s) and mrad/(N*m*s) (Table II)
  kd: [0, 0, 0, 0, 0, 0]                # k_d (not in Table II)
  contact_wrench: [0.5, 0.5, 0.5, 0.02, 0.02, 0.02]  # integrate only in contact (0: always)
  max_step: [0.003, 0.003, 0.003, 0.02, 0.02, 0.02]  # largest increment per step, m and rad
  integral_limit: [0.001, 0.001, 0.001, 0.01, 0.01, 0.01]  # anti-windup, m and rad per step
  max_input_wrench: [60, 60, 60, 2, 2, 2]             # measured wrench beyond this: a sensor fault
  max_target_distance_m: 1.0            # a target farther than this from the TCP: a fault
  max_increment: [1.0, 1.0, 1.0, 3.15, 3.15, 3.15]   # received dX^L beyond this: invalid
  gripper_max_opening_m: 0.08           # the gripper's opening range (references are clamped)
  gripper_force_limit_n: 20             # squeeze limit sent with every position command
)";

static std::string defaults() { return std::string(apps::kCommonDefaultsYaml) + kFollowerDefaultsYaml; }

static nodes::FollowerNodeParams follower_params(const rt::Config &c, const apps::CommonSettings &s) {
  nodes::FollowerNodeParams p;
  p.timing = s.timing;
  control::FollowerParams &f = p.controller;
  f.stiffness = apps::vec6_key(c, "follower.K", true);
  f.damping = apps::vec6_key(c, "follower.B", true);
  f.tau_v_s = apps::num_key(c, "follower.tau_v_s", 0, 10);
  const std::string d = c.choice("follower.damping_on", {"velocity", "velocity_error"});
  f.damping_on = d == "velocity" ? control::DampingOn::Velocity : control::DampingOn::VelocityError;
  f.kp = apps::vec6_key(c, "follower.kp", true);
  f.ki = apps::vec6_key(c, "follower.ki", true);
  f.kd = apps::vec6_key(c, "follower.kd", true);
  f.contact_wrench = apps::vec6_key(c, "follower.contact_wrench", true);
  f.max_step = apps::vec6_key(c, "follower.max_step");
  f.integral_limit = apps::vec6_key(c, "follower.integral_limit", true);
  f.max_input_wrench = apps::vec6_key(c, "follower.max_input_wrench");
  f.max_target_distance_m = apps::num_key(c, "follower.max_target_distance_m", 1e-6, 100);
  f.rate_hz = s.loop_rate_hz;
  p.max_increment = apps::vec6_key(c, "follower.max_increment");
  p.gripper_max_opening_m = apps::num_key(c, "follower.gripper_max_opening_m", 1e-6, 10);
  p.gripper_force_limit_n = apps::num_key(c, "follower.gripper_force_limit_n", 1e-6, 1e4);
  const control::ParamError e = p.validate();
  if (!e.ok()) throw rt::ConfigError("follower parameters: " + e.message());
  return p;
}

int main(int argc, char **argv) {
  CLI::App app{
      "d6-follower: the follower's impedance node. Runs the Delta6 impedance loop at loop.rate_hz on the latest\n"
      "<prefix>DELTA6_SAMPLE, ARM_STATE and GRIPPER_STATE towards X^F_0 + dX^L of the received TELEOP_SETPOINT,\n"
      "publishes ARM_COMMAND and GRIPPER_COMMAND (the gripper's position reference), and sends TELEOP_FEEDBACK\n"
      "(W^F_ext, grip force) at teleop.rate_hz through the network model.\n"
      "Exit: 0 stopped, 1 run-time failure, 2 usage/config error."};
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
  nodes::FollowerNodeParams fp;
  try {
    rt::load_config(cfg, o);
    if (!net.empty()) cfg.set("teleop.net=" + net);
    s = apps::read_common(cfg);
    fp = follower_params(cfg, s);
  } catch (const rt::ConfigError &e) {
    std::fprintf(stderr, "d6-follower: %s\n", e.what());
    return rt::kExitUsage;
  }
  if (o.print_config) {
    std::fputs(cfg.dump().c_str(), stdout);
    std::fputs("\n", stdout);
    return rt::kExitOk;
  }
  rt::init_logging("d6-follower", o.log_level);
  const int stop_fd = rt::install_stop_handlers();
  try {
    nodes::FollowerNode node;
    const control::ParamError pe = node.configure(fp);
    if (!pe.ok()) throw std::runtime_error("follower node: " + pe.message());
    rt::Bus bus(s.lcm_url);
    std::unique_ptr<rt::Bus> own_teleop;
    if (s.teleop_url != s.lcm_url) own_teleop = std::make_unique<rt::Bus>(s.teleop_url);
    rt::Bus &tbus = own_teleop ? *own_teleop : bus;
    apps::LocalInputs inputs(bus, s.prefix, s.timing);
    apps::TeleopLeg<d6lcm::teleop_feedback_t> leg(tbus, s.teleop_prefix + "TELEOP_FEEDBACK", s.link);
    uint64_t malformed_teleop_seq = 0;
    tbus.subscribe<d6lcm::teleop_setpoint_t>(
        s.teleop_prefix + "TELEOP_SETPOINT", [&](const d6lcm::teleop_setpoint_t &m, const rt::RxMeta &meta) {
          nodes::TeleopSetpoint sp;
          if (!apps::from_lcm(m, sp)) {
            ++malformed_teleop_seq;
            return;
          }
          node.offer_setpoint(sp, meta.arrival_ns);
        });
    rt::HealthPublisher health(bus, "d6-follower", s.prefix + "HEALTH");
    spdlog::info("event=start lcm_url={} prefix=\"{}\" teleop_url={} net={} rate_hz={} tele_hz={}", s.lcm_url,
                 s.prefix, s.teleop_url, s.net, s.loop_rate_hz, s.tele_rate_hz);
    rt::apply_realtime(s.realtime_priority, !o.no_realtime);
    rt::PeriodicLoop loop(static_cast<int64_t>(1e9 / s.loop_rate_hz));
    nodes::Hold last_hold = nodes::Hold::NoArmState;
    bool last_fresh = false;
    auto in = [&] {
      nodes::FollowerNodeInputs i;
      i.sensor = inputs.sensor;
      i.arm = inputs.arm;
      i.gripper = inputs.gripper;
      return i;
    };
    apps::LoopHooks hooks;
    hooks.tick = [&](int64_t now) {
      const nodes::FollowerNodeOutput &out = node.step(in(), now);
      if (out.arm.send) bus.publish(s.prefix + "ARM_COMMAND", apps::to_lcm(out.arm, rt::now_ns()));
      if (out.gripper.send) bus.publish(s.prefix + "GRIPPER_COMMAND", apps::to_lcm(out.gripper, rt::now_ns()));
      if (out.hold != last_hold) {
        spdlog::info("event=hold from={} to={}", nodes::hold_name(last_hold), nodes::hold_name(out.hold));
        last_hold = out.hold;
      }
      if (out.active && out.target_fresh != last_fresh) {
        spdlog::info("event=teleop state={}", out.target_fresh ? "fresh" : "stale (target held)");
        last_fresh = out.target_fresh;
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
      else if (out.hold != nodes::Hold::None || !out.target_fresh) st = d6lcm::node_health_t::STATE_DEGRADED;
      health.maybe_publish(now, hc, st,
                           std::string("hold=") + nodes::hold_name(out.hold) +
                               " teleop=" + (out.target_fresh ? "fresh" : "stale") +
                               " controller_fault=" + control::fault_name(node.controller().fault()));
    };
    hooks.tele = [&](int64_t now) {
      if (const auto m = node.feedback(in(), now)) leg.send(apps::to_lcm(*m), now);
    };
    hooks.next_arrival = [&] { return leg.next_arrival_ns(); };
    hooks.flush = [&](int64_t now) { leg.flush(now); };
    std::vector<rt::Bus *> buses{&bus};
    if (own_teleop) buses.push_back(own_teleop.get());
    apps::run_loop(buses, stop_fd, loop, static_cast<int64_t>(1e9 / s.tele_rate_hz), hooks);
    const nodes::NodeCounters &c = node.counters();
    spdlog::info("event=stop signal={} steps={} commands={} holds={} sensor_invalid={} sensor_stale={} arm_stale={} "
                 "teleop_received={} teleop_invalid={} teleop_late={} teleop_timeouts={} feedback_sent={} lost={}",
                 rt::stop_signal(), c.steps, c.commands, c.holds, c.sensor_invalid, c.sensor_stale, c.arm_stale,
                 c.teleop_received, c.teleop_invalid, c.teleop_late, c.teleop_timeouts, leg.sent(), leg.lost());
  } catch (const std::exception &e) {
    spdlog::error("event=failure reason=\"{}\"", e.what());
    return rt::kExitFailure;
  }
  return rt::kExitOk;
}
