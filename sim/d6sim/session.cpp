#include "d6sim/session.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace d6sim {

namespace ctl = d6::control;

/// p.num(key), finite and > 0 / ≥ 0, or a ConfigError naming the key.
static double positive(const Params &p, const std::string &key) {
  const double v = p.num(key);
  if (!(v > 0) || !std::isfinite(v)) throw ConfigError("bad value for " + key + ": must be > 0");
  return v;
}
static double nonnegative(const Params &p, const std::string &key) {
  const double v = p.num(key);
  if (!(v >= 0) || !std::isfinite(v)) throw ConfigError("bad value for " + key + ": must be >= 0");
  return v;
}

d6_params_t delta6_params(const Params &p) {
  d6_params_t d;
  d6_params_default(&d);
  d.k_s_nm_per_rad = p.num("delta6.k_s_nm_per_rad");
  if (d6_variant_from_name(p.str("delta6.variant").c_str(), &d.variant) != D6_OK)
    throw ConfigError("bad value '" + p.str("delta6.variant") +
                      "' for delta6.variant: expected original or double-springs-roll-pitch");
  if (d6_params_validate(&d) != D6_OK) throw ConfigError("delta6.k_s_nm_per_rad: invalid Delta6 parameters");
  return d;
}

static ArmProfile arm_profile(const Params &p, const std::string &side) {
  const std::string a = side + ".arm.";
  ArmProfile ap;
  ap.name = p.str(a + "profile");
  ap.f_c_hz = p.num("rates.f_c_hz");
  ap.delay_s = p.num(a + "delay_s");
  ap.bandwidth_hz = p.num(a + "bandwidth_hz");
  ap.damping_ratio = p.num(a + "damping_ratio");
  ap.v_max_mps = p.num(a + "v_max_mps");
  ap.a_max_mps2 = p.num(a + "a_max_mps2");
  ap.w_max_radps = p.num(a + "w_max_radps");
  ap.alpha_max_radps2 = p.num(a + "alpha_max_radps2");
  const std::string rep = p.str(a + "state_report");
  if (rep != "measured" && rep != "commanded")
    throw ConfigError("bad value '" + rep + "' for " + a + "state_report: expected measured or commanded");
  ap.report_commanded = rep == "commanded";
  ap.report_seq = p.flag(a + "report_seq");
  try {
    validate(ap);
  } catch (const std::invalid_argument &e) {
    // "arm NAME: FIELD must be …" → "bad value for SIDE.arm.FIELD: must be …"
    const std::string w = e.what();
    const size_t c = w.find(": "), sp = c == std::string::npos ? c : w.find(' ', c + 2);
    if (sp == std::string::npos) throw ConfigError(side + ".arm: " + w);
    const std::string field = w.substr(c + 2, sp - c - 2);
    const std::string key = field == "f_c_hz" ? "rates.f_c_hz" : a + field;
    throw ConfigError("bad value for " + key + ": " + w.substr(sp + 1));
  }
  return ap;
}

RigConfig rig_config(const Params &p, const std::string &side, uint32_t seed) {
  RigConfig c;
  c.name = side;
  c.arm = arm_profile(p, side);
  c.compliance.d6 = delta6_params(p);
  c.compliance.damping_lin_ns_per_m = nonnegative(p, "delta6.damping_lin_ns_per_m");
  c.compliance.damping_ang_nms_per_rad = nonnegative(p, "delta6.damping_ang_nms_per_rad");
  c.tcp_mass_kg = positive(p, "delta6.tcp_mass_kg");
  c.tcp_inertia_kgm2 = positive(p, "delta6.tcp_inertia_kgm2");
  c.tip_radius_m = positive(p, "delta6.tip_radius_m");
  c.sensing = p.str("delta6.sensing");
  if (c.sensing != "fixed" && c.sensing != "fixed-wire" && c.sensing != "double")
    throw ConfigError("bad value '" + c.sensing + "' for delta6.sensing: expected fixed, fixed-wire or double");
  c.encoder_noise_counts = nonnegative(p, "delta6.encoder_noise_counts");
  c.seed = seed;
  return c;
}

namespace {

/// A controller's ParamError ("admittance.damping[2]: must be …") as the
/// params.yaml key it came from ("leader.B.z"), through `keys` (controller
/// field → YAML key); a 6-vector's index becomes its component name unless the
/// YAML key is one scalar for all axes.
ConfigError yaml_error(const std::string &side, const ctl::ParamError &e,
                       const std::vector<std::pair<std::string, std::string>> &keys,
                       const std::vector<std::string> &scalar_keys = {}) {
  static const char *const kAxis[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  std::string field = e.parameter, index;
  const size_t b = field.find('[');
  if (b != std::string::npos) {
    index = field.substr(b + 1, field.find(']') - b - 1);
    field = field.substr(0, b);
  }
  for (const auto &k : keys) {
    if (k.first != field) continue;
    std::string key = k.second;
    const bool scalar = std::find(scalar_keys.begin(), scalar_keys.end(), key) != scalar_keys.end();
    if (!index.empty() && !scalar && index.size() == 1 && index[0] >= '0' && index[0] <= '5')
      key += std::string(".") + kAxis[index[0] - '0'];
    return ConfigError("bad value for " + key + ": " + e.reason + " (" + side + " controller's " + e.parameter + ")");
  }
  return ConfigError(side + ": " + e.message());
}

}  // namespace

ctl::LeaderParams leader_params(const Params &p) {
  ctl::LeaderParams lp;
  lp.admittance.damping = p.vec6("leader.B");
  lp.notch.sample_rate_hz = p.num("rates.f_admt_hz");
  lp.notch.f0_hz = Vec6::Constant(p.num("leader.notch.f0_hz"));
  lp.notch.kappa = Vec6::Constant(p.num("leader.notch.kappa"));
  lp.notch.lambda = Vec6::Constant(p.flag("leader.notch.enabled") ? p.num("leader.notch.lambda") : 0.0);
  lp.render.delta6 = delta6_params(p);
  const ctl::ParamError e = lp.validate();
  if (!e.ok())
    throw yaml_error("leader", e,
                     {{"admittance.damping", "leader.B"},
                      {"notch.sample_rate_hz", "rates.f_admt_hz"},
                      {"notch.f0_hz", "leader.notch.f0_hz"},
                      {"notch.kappa", "leader.notch.kappa"},
                      {"notch.lambda", "leader.notch.lambda"}},
                     {"leader.notch.f0_hz", "leader.notch.kappa", "leader.notch.lambda"});
  return lp;
}

ctl::FollowerParams follower_params(const Params &p) {
  ctl::FollowerParams fp;
  fp.stiffness = p.vec6("follower.K");
  fp.damping = p.vec6("follower.B");
  fp.tau_v_s = p.num("follower.tau_v_s");
  fp.kp = p.vec6("follower.kp");
  fp.ki = p.vec6("follower.ki");
  fp.kd = p.vec6("follower.kd");
  const std::string damp = p.str("follower.damping_on");
  if (damp == "velocity")
    fp.damping_on = ctl::DampingOn::Velocity;
  else if (damp == "velocity_error")
    fp.damping_on = ctl::DampingOn::VelocityError;
  else
    throw ConfigError("bad value '" + damp + "' for follower.damping_on: expected velocity or velocity_error");
  fp.contact_wrench = p.vec6("follower.contact_wrench");
  const ctl::ParamError e = fp.validate();
  if (!e.ok())
    throw yaml_error("follower", e,
                     {{"stiffness", "follower.K"},
                      {"damping", "follower.B"},
                      {"tau_v_s", "follower.tau_v_s"},
                      {"kp", "follower.kp"},
                      {"ki", "follower.ki"},
                      {"kd", "follower.kd"},
                      {"contact_wrench", "follower.contact_wrench"}});
  return fp;
}

d6::netem::LinkParams link_params(const Params &p, const std::string &net, uint64_t seed) {
  const std::string k = "network." + net;
  if (!p.has(k + ".delay_mean_ms"))
    throw ConfigError("unknown network condition '" + net + "' (known: local good fair poor)");
  d6::netem::LinkParams l;
  l.delay_mean_s = 1e-3 * p.num(k + ".delay_mean_ms");
  l.delay_std_s = 1e-3 * p.num(k + ".delay_std_ms");
  l.loss_probability = 1e-2 * p.num(k + ".loss_pct");
  l.allow_reordering = p.flag("server.reordering");
  l.seed = seed;
  const std::string bad = l.invalid_field();
  if (!bad.empty()) {
    const std::string key = bad == "delay_mean_s" ? "delay_mean_ms" : bad == "delay_std_s" ? "delay_std_ms" : "loss_pct";
    throw ConfigError("bad value for " + k + "." + key + (key == "loss_pct" ? ": must be in [0, 100]" : ": must be >= 0"));
  }
  return l;
}

PlateConfig plate_config(const Params &p, double z_m) {
  PlateConfig c;
  c.z_m = z_m;
  c.mu = nonnegative(p, "plate.mu");
  c.stiffness_npm = positive(p, "plate.stiffness_npm");
  c.damping_nspm = nonnegative(p, "plate.damping_nspm");
  return c;
}

HandParams hand_params(const Params &p) {
  HandParams hp;
  hp.k_npm = positive(p, "hand.k_npm");
  hp.b_nspm = nonnegative(p, "hand.b_nspm");
  hp.k_rot_nm_per_rad = nonnegative(p, "hand.k_rot_nm_per_rad");
  hp.b_rot_nms_per_rad = nonnegative(p, "hand.b_rot_nms_per_rad");
  return hp;
}

static int64_t period_ns(const Params &p, const std::string &key) {
  const double f = p.num(key);
  if (!(f > 0) || f > 1e4) throw ConfigError("bad value for " + key + ": must be in (0, 10000] Hz");
  return static_cast<int64_t>(std::llround(1e9 / f));
}

void validate_params(const Params &p) {
  for (const char *k : {"rates.f_physics_hz", "rates.f_c_hz", "rates.f_admt_hz", "rates.f_impd_hz", "rates.f_tele_hz"})
    period_ns(p, k);
  for (const char *side : {"leader", "follower"}) rig_config(p, side, 1);
  leader_params(p);
  follower_params(p);
  for (const std::string &net : p.children("network")) link_params(p, net, 1);
  plate_config(p, 0.0);
  hand_params(p);
  ctl::WatchdogParams wp;
  wp.timeout_s = p.num("teleop.watchdog_timeout_s");
  if (!wp.valid()) throw ConfigError("bad value for teleop.watchdog_timeout_s: expected > 0 s");
  const double legs = p.num("server.legs");
  if (legs != 1.0 && legs != 2.0) throw ConfigError("bad value for server.legs: expected 1 or 2");
  p.flag("server.reordering");
}

Session::Session(const Params &p, const SessionConfig &c)
    : world_(1.0 / p.num("rates.f_physics_hz")),
      l2f_(link_params(p, c.net, 2 * c.seed + 1)),
      l2f2_(link_params(p, c.net, 0x9e3779b97f4a7c15ull ^ (2 * c.seed + 1))),
      f2l_(link_params(p, c.net, 2 * c.seed + 2)),
      f2l2_(link_params(p, c.net, 0x9e3779b97f4a7c15ull ^ (2 * c.seed + 2))) {
  stop_ = c.stop;
  const double legs = p.num("server.legs");
  if (legs != 1.0 && legs != 2.0) throw ConfigError("bad value for server.legs: expected 1 or 2");
  legs_ = static_cast<int>(legs);
  ctl::WatchdogParams wp;
  wp.timeout_s = p.num("teleop.watchdog_timeout_s");
  if (!wp.valid()) throw ConfigError("bad value for teleop.watchdog_timeout_s: expected > 0 s");
  fc_period_ns_ = period_ns(p, "rates.f_c_hz");
  loop_l_ns_ = period_ns(p, "rates.f_admt_hz");
  loop_f_ns_ = period_ns(p, "rates.f_impd_hz");
  tele_ns_ = period_ns(p, "rates.f_tele_hz");
  // The nodes' input rules as the processes use them, with timeouts no
  // shorter than a few periods of the world's own rates; the teleop age check
  // is off: both ends read the one world clock, and the emulated two-leg
  // server may exceed the hold timeout on a message while the arrival-time
  // watchdog decides (as before the nodes existed).
  d6::nodes::NodeTiming timing;
  timing.teleop = wp;
  timing.teleop_max_age_s = 0.0;
  timing.sensor_timeout_s = std::max(timing.sensor_timeout_s, 5.0 / p.num("rates.f_physics_hz"));
  timing.arm_state_timeout_s = std::max(timing.arm_state_timeout_s, 5.0 / p.num("rates.f_c_hz"));
  if (c.leader) {
    leader_ = &world_.add_rig(rig_config(p, "leader", static_cast<uint32_t>(3 * c.seed + 1)));
    if (c.leader_clamped) leader_->clamp();
    d6::nodes::LeaderNodeParams np;
    np.controller = leader_params(p);
    np.timing = timing;
    np.timing.dt_s = 1.0 / p.num("rates.f_admt_hz");
    const ctl::ParamError e = lnode_.configure(np);
    if (!e.ok()) throw ConfigError("leader: " + e.message());
  }
  if (c.follower) {
    follower_ = &world_.add_rig(rig_config(p, "follower", static_cast<uint32_t>(3 * c.seed + 2)));
    d6::nodes::FollowerNodeParams np;
    np.controller = follower_params(p);
    np.timing = timing;
    np.timing.dt_s = 1.0 / p.num("rates.f_impd_hz");
    const ctl::ParamError e = fnode_.configure(np);
    if (!e.ok()) throw ConfigError("follower: " + e.message());
    if (c.follower_plate_depth_m)
      follower_->add_plate(plate_config(p, follower_->tcp_pose()[2] + *c.follower_plate_depth_m));
  }
  publish_arm_states();
  // Before the first physics step there is no sensor sample yet: the Delta6
  // rests at its neutral pose, which is what the controllers start from.
  auto at_rest = [this](const Rig &r) {
    d6::nodes::SensorSample s = sensor_sample(r, world_.t_ns());
    s.valid = true;
    s.pose_tcp = delta6_state(r).pose;
    s.wrench_tcp.setZero();
    return s;
  };
  if (leader_ && !lnode_.activate(lin_.arm, at_rest(*leader_)))
    throw std::runtime_error("leader controller refused to activate");
  if (follower_ && !fnode_.activate(fin_.arm, at_rest(*follower_)))
    throw std::runtime_error("follower controller refused to activate");
}

ctl::FrameState Session::flange_state(const Rig &r) {
  ctl::FrameState s;
  s.pose = r.arm().reported_pose();
  const Vec3 w = omega_from_rates(s.pose.tail<3>(), r.arm().rate().tail<3>());
  s.twist << r.arm().rate().head<3>(), w;
  return s;
}

ctl::FrameState Session::delta6_state(const Rig &r) {
  ctl::FrameState s;
  s.pose = r.sample().valid ? r.sample().pose_rel : neutral_pose(r.config().compliance.d6);
  return s;
}

d6::nodes::SensorSample Session::sensor_sample(const Rig &r, int64_t t_ns) {
  d6::nodes::SensorSample s;
  s.present = true;
  s.t_ns = t_ns;
  s.valid = r.sample().valid;
  s.wrench_tcp = r.sample().wrench_tcp;
  s.pose_tcp = r.sample().pose_rel;
  return s;
}

Vec6 Session::leader_tcp_measured() const {
  return leader_ ? pose_compose(lin_.arm.flange.pose, delta6_state(*leader_).pose) : Vec6::Zero();
}
Vec6 Session::follower_tcp_measured() const {
  return follower_ ? pose_compose(fin_.arm.flange.pose, delta6_state(*follower_).pose) : Vec6::Zero();
}

uint64_t Session::packets_lost() const {
  return l2f_.link().lost() + f2l_.link().lost() + l2f2_.link().lost() + f2l2_.link().lost();
}
/// Messages sent by the clients (a relayed message is not counted twice).
uint64_t Session::packets_sent() const { return l2f_.link().sent() + f2l_.link().sent(); }

void Session::publish_arm_states() {
  const int64_t now = world_.t_ns();
  if (leader_) {
    lin_.arm.present = true;
    lin_.arm.t_ns = now;
    lin_.arm.flange = flange_state(*leader_);
  }
  if (follower_) {
    fin_.arm.present = true;
    fin_.arm.t_ns = now;
    fin_.arm.flange = flange_state(*follower_);
    fin_.arm.command_seq_applied = follower_->arm().reported_command_seq();
  }
}

void Session::sample_sensors() {
  if (leader_) lin_.sensor = sensor_sample(*leader_, world_.t_ns());
  if (follower_) fin_.sensor = sensor_sample(*follower_, world_.t_ns());
}

void Session::leader_tick() {
  const d6::nodes::LeaderNodeOutput &out = lnode_.step(lin_, world_.t_ns());
  if (out.arm.send) leader_->arm().command(out.arm.flange_pose);
}

void Session::follower_tick() {
  if (follower_local_target)
    fin_.local_target = follower_local_target(t_s());
  else
    fin_.local_target.reset();
  const d6::nodes::FollowerNodeOutput &out = fnode_.step(fin_, world_.t_ns());
  if (out.arm.send) follower_->arm().command(out.arm.flange_pose, out.arm.seq);
}

void Session::tele_tick() {
  const int64_t now = world_.t_ns();
  // Leader → server → follower: ΔX^L.
  if (leader_motion_source) {
    d6::nodes::TeleopSetpoint m;
    m.seq = ++seq_l2f_;
    m.source_time_ns = now;
    m.dx_leader = leader_motion_source(t_s());
    l2f_.send(m, now);
  } else if (leader_) {
    if (const auto m = lnode_.setpoint(lin_, now)) l2f_.send(*m, now);
  }
  // Follower → server → leader: W^F_ext.
  if (follower_wrench_source) {
    d6::nodes::TeleopFeedback m;
    m.seq = ++seq_f2l_;
    m.source_time_ns = now;
    m.wrench_ext = follower_wrench_source(t_s());
    f2l_.send(m, now);
  } else if (follower_) {
    if (const auto m = fnode_.feedback(fin_, now)) f2l_.send(*m, now);
  }
}

void Session::deliver() {
  const int64_t now = world_.t_ns();
  int64_t arr = 0;
  d6::nodes::TeleopSetpoint sp;
  d6::nodes::TeleopFeedback fb;
  if (legs_ == 2) {  // the server relays each message the moment it arrives
    while (l2f_.receive(now, sp, &arr)) l2f2_.send(sp, arr);
    while (f2l_.receive(now, fb, &arr)) f2l2_.send(fb, arr);
  }
  auto &to_f = legs_ == 2 ? l2f2_ : l2f_;
  auto &to_l = legs_ == 2 ? f2l2_ : f2l_;
  while (to_f.receive(now, sp, &arr)) fnode_.offer_setpoint(sp, arr);
  while (to_l.receive(now, fb, &arr)) lnode_.offer_feedback(fb, arr);
}

void Session::step() {
  if (stop_ && *stop_) throw Interrupted();
  if (before_step) before_step(*this);
  world_.step();
  sample_sensors();
  const int64_t now = world_.t_ns();
  if (now >= next_fc_) {
    publish_arm_states();
    while (next_fc_ <= now) next_fc_ += fc_period_ns_;
  }
  if (now >= next_tele_) {
    tele_tick();
    while (next_tele_ <= now) next_tele_ += tele_ns_;
  }
  deliver();
  if (leader_ && now >= next_l_) {
    leader_tick();
    while (next_l_ <= now) next_l_ += loop_l_ns_;
  }
  if (follower_ && now >= next_f_) {
    follower_tick();
    while (next_f_ <= now) next_f_ += loop_f_ns_;
  }
}

void Session::run_until(double t_s_end) {
  const int64_t end = static_cast<int64_t>(std::llround(t_s_end * 1e9));
  while (world_.t_ns() < end) step();
}

}  // namespace d6sim
