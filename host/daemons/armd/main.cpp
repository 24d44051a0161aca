// armd: owns one arm (and its gripper) through a driver (`--driver NAME`,
// host/arm registry) at f_c. Every cycle it applies the latest ARM_COMMAND
// through the guard (workspace box, step/speed limits, command watchdog,
// e-stop latch) and GRIPPER_COMMAND through the gripper checks, and publishes
// ARM_STATE and GRIPPER_STATE; HEALTH at 1 Hz. See README.md.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include "arm/driver.hpp"
#include "arm/guard.hpp"
#include "d6lcm/arm_command_t.hpp"
#include "d6lcm/arm_state_t.hpp"
#include "d6lcm/gripper_command_t.hpp"
#include "d6lcm/gripper_state_t.hpp"
#include "runtime/bus.hpp"
#include "runtime/clock.hpp"
#include "runtime/config.hpp"
#include "runtime/health.hpp"
#include "runtime/loop.hpp"
#include "runtime/process.hpp"
#include "runtime/report.hpp"

namespace {

using namespace d6;

const char *kDefaults = R"(
lcm:
  url: "udpm://239.255.76.67:7667?ttl=0"
  prefix: ""                 # prepended to every channel name ("L.", "F.")
channels:
  arm_command: ARM_COMMAND
  arm_state: ARM_STATE
  gripper_command: GRIPPER_COMMAND
  gripper_state: GRIPPER_STATE
  health: HEALTH
loop:
  rate_hz: 250               # f_c (Table II)
realtime:
  priority: 80               # SCHED_FIFO priority where permitted
driver:
  name: sim                  # --driver NAME; each driver's keys are under driver.NAME
guard:
  # flange position box in the arm base frame: [x_min, y_min, z_min, x_max, y_max, z_max] (m)
  workspace_box_m: [-0.5, -0.5, -0.5, 0.5, 0.5, 0.5]
  workspace_action: clamp    # clamp | refuse a target outside the box
  max_step_m: 0.002          # per cycle, whatever the period
  max_step_rad: 0.02
  max_speed_mps: 0.25        # Lite6: TCP <= 0.5 m/s
  max_speed_radps: 1.0
  step_action: clamp         # clamp | refuse a target that needs a larger step
  max_jump_m: 0.05           # a target this far from the setpoint is refused
  max_jump_rad: 0.5
  command_timeout_s: 0.1     # no fresh ARM_COMMAND for this long: hold
gripper:
  max_opening_m: 0.1
  max_force_n: 40.0
  command_timeout_s: 0.25    # stale: a force reference renders zero, a position is held
)";

std::string defaults_yaml() {
  YAML::Node n = YAML::Load(kDefaults);
  n["lcm"]["url"] = std::string(rt::kDefaultLcmUrl);
  for (const auto &d : arm::drivers()) n["driver"][d.name] = YAML::Load(d.defaults_yaml);
  YAML::Emitter e;
  e << n;
  return e.c_str();
}

arm::Action action(const rt::Config &cfg, const std::string &key) {
  return cfg.choice(key, {"clamp", "refuse"}) == "clamp" ? arm::Action::Clamp : arm::Action::Refuse;
}

arm::GuardParams guard_params(const rt::Config &cfg) {
  arm::GuardParams p;
  const auto box = cfg.vec6("guard.workspace_box_m");
  p.box_min = {box[0], box[1], box[2]};
  p.box_max = {box[3], box[4], box[5]};
  p.workspace_action = action(cfg, "guard.workspace_action");
  p.max_step_m = cfg.num_in("guard.max_step_m", 1e-6, 0.1);
  p.max_step_rad = cfg.num_in("guard.max_step_rad", 1e-6, 1.0);
  p.max_speed_mps = cfg.num_in("guard.max_speed_mps", 1e-4, 10.0);
  p.max_speed_radps = cfg.num_in("guard.max_speed_radps", 1e-4, 20.0);
  p.step_action = action(cfg, "guard.step_action");
  p.max_jump_m = cfg.num_in("guard.max_jump_m", 1e-4, 2.0);
  p.max_jump_rad = cfg.num_in("guard.max_jump_rad", 1e-4, 6.3);
  p.command_timeout_s = cfg.num_in("guard.command_timeout_s", 1e-3, 10.0);
  const std::string why = p.check();
  if (!why.empty()) throw rt::ConfigError("guard.workspace_box_m: " + why);
  return p;
}

arm::GripperGuardParams gripper_params(const rt::Config &cfg) {
  arm::GripperGuardParams p;
  p.max_opening_m = cfg.num_in("gripper.max_opening_m", 1e-4, 1.0);
  p.max_force_n = cfg.num_in("gripper.max_force_n", 1e-3, 1000.0);
  p.command_timeout_s = cfg.num_in("gripper.command_timeout_s", 1e-3, 10.0);
  return p;
}

const char *mode_name(int8_t m) {
  switch (m) {
    case arm::kModeIdle: return "idle";
    case arm::kModePosition: return "position";
    case arm::kModeHold: return "hold";
    case arm::kModeEstop: return "estop";
    case arm::kModeFault: return "fault";
  }
  return "?";
}

struct Settings {
  std::string prefix;
  std::string ch_cmd, ch_state, ch_gcmd, ch_gstate, ch_health;
  double rate_hz = 250;
  int priority = 80;
};

int run(rt::Config &cfg, const rt::CommonOptions &co, const arm::DriverInfo &info) {
  Settings s;
  s.prefix = cfg.str("lcm.prefix");
  s.ch_cmd = s.prefix + cfg.str("channels.arm_command");
  s.ch_state = s.prefix + cfg.str("channels.arm_state");
  s.ch_gcmd = s.prefix + cfg.str("channels.gripper_command");
  s.ch_gstate = s.prefix + cfg.str("channels.gripper_state");
  s.ch_health = s.prefix + cfg.str("channels.health");
  s.rate_hz = cfg.num_in("loop.rate_hz", 10, 2000);
  s.priority = static_cast<int>(cfg.integer("realtime.priority", 1, 99));
  const arm::GuardParams gp = guard_params(cfg);
  const arm::GripperGuardParams ggp = gripper_params(cfg);
  std::unique_ptr<arm::ArmDriver> driver = info.make(cfg);  // ConfigError: exit 2 in main
  if (co.print_config) {  // every key checked above
    std::printf("%s\n", cfg.dump().c_str());
    return rt::kExitOk;
  }

  rt::init_logging("armd", co.log_level);
  rt::install_stop_handlers();
  std::unique_ptr<rt::Bus> bus;
  try {
    bus = std::make_unique<rt::Bus>(cfg.str("lcm.url"));
  } catch (const rt::BusError &e) {
    spdlog::error("event=exit reason=\"{}\"", e.what());
    return rt::kExitFailure;
  }
  spdlog::info("event=start driver={} rate_hz={} lcm_url={} prefix=\"{}\" max_step_m={} max_speed_mps={} "
               "command_timeout_s={}",
               info.name, s.rate_hz, bus->url(), s.prefix, gp.max_step_m, gp.max_speed_mps, gp.command_timeout_s);
  rt::apply_realtime(s.priority, !co.no_realtime);
  if (!driver->connect()) spdlog::warn("event=connect state=failed reason=\"{}\" (retrying)", driver->status().fault_text);

  arm::Guard guard(gp);
  arm::GripperGuard gguard(ggp);
  bus->subscribe<d6lcm::arm_command_t>(s.ch_cmd, [&](const d6lcm::arm_command_t &m, const rt::RxMeta &meta) {
    arm::Command c;
    c.t_ns = m.t_ns;
    c.seq = m.seq;
    c.request = m.request;
    for (int i = 0; i < 6; ++i) c.target[i] = m.flange_pose_target_m_rad[i];
    const arm::Offer o = guard.offer(c, meta.arrival_ns);
    if (o == arm::Offer::EStop) {
      driver->estop();
      spdlog::warn("event=estop seq={} state=latched", m.seq);
    } else if (o == arm::Offer::Reset) {
      const bool ok = driver->reset();
      spdlog::info("event=reset seq={} driver_reset={}", m.seq, ok ? "ok" : "failed");
    } else if (o != arm::Offer::Accepted) {
      spdlog::debug("event=command_dropped seq={} why={}", m.seq, arm::to_string(o));
    }
  });
  bus->subscribe<d6lcm::gripper_command_t>(s.ch_gcmd,
                                           [&](const d6lcm::gripper_command_t &m, const rt::RxMeta &meta) {
                                             arm::GripperTarget g;
                                             g.mode = m.mode;
                                             g.position_m = m.position_target_m;
                                             g.force_n = m.force_target_n;
                                             g.force_limit_n = m.force_limit_n;
                                             g.seq = m.seq;
                                             gguard.offer(g, m.t_ns, meta.arrival_ns);
                                           });
  rt::HealthPublisher health(*bus, "armd", s.ch_health);
  rt::PeriodicLoop loop(static_cast<int64_t>(std::llround(1e9 / s.rate_hz)));
  rt::RunReport report("armd");  // --stats: wall and CPU time from here
  const double period_s = 1.0 / s.rate_hz;

  arm::ArmReading reading;
  bool have_reading = false, last_ok = false, logged_ok = false;
  int64_t prev_tick = 0, state_seq = 0, gripper_seq = 0;
  int32_t logged_flags = 0;
  int8_t logged_mode = -1;
  int32_t logged_fault = -1;
  int64_t flags_logged_ns = 0;
  while (!rt::stop_requested()) {
    const int64_t tick = loop.wait_next();
    if (bus->handle(0) < 0) {
      spdlog::error("event=exit reason=\"LCM receive failed on {}\"", bus->url());
      return rt::kExitFailure;
    }
    const double dt = prev_tick ? static_cast<double>(tick - prev_tick) * 1e-9 : period_s;
    prev_tick = tick;
    const int64_t now = rt::now_ns();
    const bool arm_ok = have_reading && last_ok;
    const arm::GuardOutput g = guard.step(now, dt, arm_ok, reading.flange_pose);
    arm::GripperTarget gt;
    const bool send_gripper = arm_ok && !guard.estop_latched() && gguard.target(now, gt);
    const bool ok = driver->cycle(now, g.send ? &g.target : nullptr, send_gripper ? &gt : nullptr, reading);
    const arm::DriverStatus st = driver->status();
    if (ok) have_reading = true;
    last_ok = ok;
    if (ok != logged_ok || (!ok && st.fault_code != logged_fault)) {
      if (ok)
        spdlog::info("event=link state=up driver={} (resuming from the current pose)", info.name);
      else
        spdlog::warn("event=link state=fault code={} fault=\"{}\" reason=\"{}\" (not commanding)", st.fault_code,
                     arm::fault_name(st.fault_code), st.fault_text);
      logged_ok = ok;
      logged_fault = ok ? arm::kFaultNone : st.fault_code;
    }
    int8_t mode = g.mode;
    if (guard.estop_latched())
      mode = arm::kModeEstop;
    else if (!ok)
      mode = arm::kModeFault;
    else if (mode == arm::kModeFault)
      mode = arm::kModeIdle;  // the link came back during this cycle
    // Mode changes at once; guard flag changes (clamped step aside) at most once a second.
    const int32_t flags = g.flags & ~arm::kGuardClampedStep;
    if (mode != logged_mode || (flags != logged_flags && now - flags_logged_ns >= 1000000000LL)) {
      spdlog::info("event=mode mode={} guard_flags={} reason=\"{}\"", mode_name(mode), g.flags,
                   mode == arm::kModeFault ? st.fault_text : g.reason);
      logged_mode = mode;
      logged_flags = flags;
      flags_logged_ns = now;
    }

    d6lcm::arm_state_t as{};
    as.t_ns = have_reading ? reading.t_ns : now;
    as.seq = ++state_seq;
    for (int i = 0; i < 6; ++i) {
      as.flange_pose_m_rad[i] = reading.flange_pose[i];
      as.flange_twist_mps_radps[i] = reading.flange_twist[i];
    }
    as.command_seq_applied = reading.command_seq_applied;
    as.mode = mode;
    as.guard_flags = g.flags;
    as.fault_code = ok ? 0 : st.fault_code;
    as.fault_text = ok ? "" : st.fault_text;
    bus->publish(s.ch_state, as);
    if (have_reading && reading.has_gripper) {
      d6lcm::gripper_state_t gs{};
      gs.t_ns = reading.t_ns;
      gs.seq = ++gripper_seq;
      gs.position_m = reading.gripper_position_m;
      gs.force_n = reading.gripper_force_n;
      gs.fault_code = reading.gripper_fault;
      bus->publish(s.ch_gstate, gs);
    }

    const arm::GuardCounters &n = guard.counters();
    rt::HealthCounters hc;
    hc.received = n.accepted + gguard.accepted();
    hc.lost = n.lost;
    hc.invalid = n.invalid + gguard.invalid() + bus->stats(s.ch_cmd).malformed + bus->stats(s.ch_gcmd).malformed;
    hc.late = n.late + gguard.late();
    hc.deadline_misses = loop.deadline_misses();
    hc.period_jitter_p99_us = static_cast<double>(loop.jitter().percentile_ns(0.99)) * 1e-3;
    int8_t hstate = d6lcm::node_health_t::STATE_OK;
    if (mode == arm::kModeFault)
      hstate = d6lcm::node_health_t::STATE_FAULT;
    else if (mode == arm::kModeHold || mode == arm::kModeEstop)
      hstate = d6lcm::node_health_t::STATE_DEGRADED;
    const std::string detail = std::string("driver=") + info.name + " mode=" + mode_name(mode) +
                               " guard_flags=" + std::to_string(g.flags) + " refused=" + std::to_string(n.refused) +
                               " clamped_step=" + std::to_string(n.clamped_step) +
                               " clamped_workspace=" + std::to_string(n.clamped_workspace) +
                               " watchdog_holds=" + std::to_string(n.watchdog_holds) +
                               " estops=" + std::to_string(n.estops) +
                               (mode == arm::kModeFault ? " fault=\"" + st.fault_text + "\""
                                : g.reason.empty()       ? std::string()
                                                         : " reason=\"" + g.reason + "\"");
    health.maybe_publish(now, hc, hstate, detail);
  }
  rt::HealthCounters hc;
  health.maybe_publish(rt::now_ns(), hc, d6lcm::node_health_t::STATE_STOPPING, "stopping", true);
  spdlog::info("event=stop signal={} cycles={} deadline_misses={} jitter_p99_us={}", rt::stop_signal(), loop.ticks(),
               loop.deadline_misses(), static_cast<double>(loop.jitter().percentile_ns(0.99)) * 1e-3);
  if (!co.stats_path.empty()) {
    report.histogram("loop_jitter", loop.jitter());
    report.value("deadline_misses", static_cast<double>(loop.deadline_misses()));
    if (!report.write(co.stats_path)) spdlog::warn("event=stats reason=\"cannot write {}\"", co.stats_path);
  }
  return rt::kExitOk;
}

}  // namespace

int main(int argc, char **argv) {
  std::string names;
  for (const auto &d : arm::drivers()) names += (names.empty() ? "" : ", ") + d.name + ": " + d.summary;
  CLI::App app{"armd: owns one arm at f_c; applies ARM_COMMAND / GRIPPER_COMMAND through the guard and "
               "publishes ARM_STATE / GRIPPER_STATE (channels prefixed by lcm.prefix)"};
  rt::CommonOptions co;
  rt::add_common_options(app, co);
  std::string driver_name;
  app.add_option("--driver", driver_name, "arm driver (driver.name): " + names);
  std::string host;
  app.add_option("--host", host, "address of the arm's controller (driver.NAME.host of the chosen driver)");
  std::map<std::string, std::string> driver_opts;
  for (const auto &d : arm::drivers())
    for (const auto &o : d.options) app.add_option(o.flag, driver_opts[o.key], o.help);
  const int pr = rt::parse_command_line(app, argc, argv, "armd");
  if (pr >= 0) return pr;
  try {
    rt::Config cfg(defaults_yaml());
    rt::load_config(cfg, co);
    if (!driver_name.empty()) cfg.set("driver.name=" + driver_name);
    for (const auto &kv : driver_opts)
      if (!kv.second.empty()) cfg.set(kv.first + "=" + kv.second);
    std::vector<std::string> allowed;
    for (const auto &d : arm::drivers()) allowed.push_back(d.name);
    const std::string name = cfg.choice("driver.name", allowed);
    if (!host.empty()) cfg.set("driver." + name + ".host=" + host);
    return run(cfg, co, *arm::find_driver(name));
  } catch (const rt::ConfigError &e) {
    std::fprintf(stderr, "armd: %s\n", e.what());
    return rt::kExitUsage;
  }
}
