#include "apps/common/node_app.hpp"

#include <signal.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include "runtime/clock.hpp"
#include "runtime/process.hpp"

namespace d6::apps {

const char *const kCommonDefaultsYaml = R"(
lcm:
  url: "udpm://239.255.76.67:7667?ttl=0"  # the host bus
  prefix: ""            # prepended to every local channel (e.g. "L." or "F." on one machine)
teleop:
  url: ""               # the teleop leg's bus; empty: the same as lcm.url
  prefix: ""            # prepended to TELEOP_SETPOINT / TELEOP_FEEDBACK
  rate_hz: 50           # f_tele (Table II)
  net: local            # network model on the sending side: local | good | fair | poor (Table I)
  seed: 1               # the network model's random seed
  reordering: true      # jittered messages may overtake (the receiver keeps the newest by seq)
  watchdog_timeout_s: 0.25  # no teleop message for this long: follower holds, leader zeroes W^L_d
  max_age_s: 0.25       # a teleop message older than this on arrival is late (0: no check)
  transport: lcm        # lcm: TELEOP_* on teleop.url through the network model above; dds: through d6-server
  dds:                  # transport dds (--teleop dds): the network is the server's (d6-server --net)
    session: s1         # the session (DDS partition) to join
    xml: ""             # the role's Cyclone XML from scripts/pki (OUT/leader.S/cyclone.xml, ...)
    domain: 0           # DDS domain id
    insecure: false     # no DDS Security (closed lab LAN only); xml may then be "" (Cyclone defaults)
loop:
  rate_hz: 150          # f_admt / f_impd (Table II)
  realtime_priority: 80 # SCHED_FIFO priority where permitted
timeouts:
  sensor_s: 0.02        # a Delta6 sample older than this: hold
  arm_state_s: 0.05     # an arm state older than this: hold
  gripper_s: 0.1        # a gripper state older than this is not used
)";

geometry::Vec6 vec6_key(const rt::Config &c, const std::string &key, bool allow_zero) {
  const std::array<double, 6> a = c.vec6(key);
  geometry::Vec6 v;
  static const char *const kAxis[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(a[i]) || a[i] < 0.0 || (!allow_zero && a[i] == 0.0))
      throw rt::ConfigError(key + ": component " + kAxis[i] + " must be finite and " + (allow_zero ? ">= 0" : "> 0"));
    v[i] = a[i];
  }
  return v;
}

double num_key(const rt::Config &c, const std::string &key, double lo, double hi) {
  const double v = c.num(key);
  if (!std::isfinite(v)) throw rt::ConfigError(key + ": expected a finite number");
  return c.num_in(key, lo, hi);
}

CommonSettings read_common(const rt::Config &c) {
  CommonSettings s;
  s.lcm_url = c.str("lcm.url");
  if (s.lcm_url.empty()) throw rt::ConfigError("lcm.url: must not be empty");
  s.prefix = c.str("lcm.prefix");
  s.teleop_url = c.str("teleop.url");
  if (s.teleop_url.empty()) s.teleop_url = s.lcm_url;
  s.teleop_prefix = c.str("teleop.prefix");
  s.tele_rate_hz = num_key(c, "teleop.rate_hz", 0.1, 1000);
  s.loop_rate_hz = num_key(c, "loop.rate_hz", 1, 2000);
  s.realtime_priority = static_cast<int>(c.integer("loop.realtime_priority", 1, 99));
  s.net = c.choice("teleop.net", {"local", "good", "fair", "poor"});
  const auto prof = netem::profile_by_name(s.net);
  s.link = prof->link(static_cast<uint64_t>(c.integer("teleop.seed", 0, (1LL << 53))), c.flag("teleop.reordering"));
  s.timing.dt_s = 1.0 / s.loop_rate_hz;
  s.timing.teleop.timeout_s = num_key(c, "teleop.watchdog_timeout_s", 1e-3, 60);
  s.timing.teleop_max_age_s = num_key(c, "teleop.max_age_s", 0, 60);
  s.timing.sensor_timeout_s = num_key(c, "timeouts.sensor_s", 1e-4, 10);
  s.timing.arm_state_timeout_s = num_key(c, "timeouts.arm_state_s", 1e-4, 10);
  s.timing.gripper_timeout_s = num_key(c, "timeouts.gripper_s", 1e-4, 10);
  return s;
}

StreamCheck::Verdict StreamCheck::check(int64_t seq, int64_t t_ns, int64_t arrival_ns) {
  if (seq < 0) return Verdict::Invalid;
  if (arrival_ns - t_ns > timeout_ns_) return Verdict::Late;             // older than the timeout
  if (t_ns - arrival_ns > timeout_ns_) return Verdict::Invalid;          // from the future
  const bool quiet = has_ && arrival_ns - arrival_ns_ > timeout_ns_;     // a restarted source
  if (has_ && !quiet && seq <= seq_) return Verdict::Late;
  if (has_ && !quiet && seq > seq_ + 1) lost_ += static_cast<uint64_t>(seq - seq_ - 1);
  has_ = true;
  seq_ = seq;
  arrival_ns_ = arrival_ns;
  return Verdict::Accept;
}

namespace {
bool finite6(const double (&a)[6]) {
  for (double v : a)
    if (!std::isfinite(v)) return false;
  return true;
}
}  // namespace

LocalInputs::LocalInputs(rt::Bus &bus, const std::string &prefix, const nodes::NodeTiming &t)
    : sensor_check_(t.sensor_timeout_s), arm_check_(t.arm_state_timeout_s), gripper_check_(t.gripper_timeout_s) {
  bus.subscribe<d6lcm::delta6_sample_t>(
      prefix + "DELTA6_SAMPLE", [this](const d6lcm::delta6_sample_t &m, const rt::RxMeta &meta) {
        const auto v = sensor_check_.check(m.sensor_seq, m.t_ns, meta.arrival_ns);
        if (v == StreamCheck::Verdict::Late) {
          ++counters.late;
          return;
        }
        nodes::SensorSample s;
        s.present = true;
        s.t_ns = m.t_ns;
        s.wrench_tcp = geometry::vec6_from(m.wrench_tcp_n_nm);
        s.pose_tcp = geometry::vec6_from(m.pose_tcp_m_rad);
        // Flagged, non-finite or beyond the mechanism's range (|pose| ≤ 0.5 m / π,
        // |W| ≤ 200 N / 10 N·m): an invalid sample, which moves nothing.
        bool ok = v == StreamCheck::Verdict::Accept && m.valid && finite6(m.wrench_tcp_n_nm) && finite6(m.pose_tcp_m_rad);
        for (int i = 0; ok && i < 6; ++i)
          ok = std::fabs(s.pose_tcp[i]) <= (i < 3 ? 0.5 : M_PI + 1e-9) && std::fabs(s.wrench_tcp[i]) <= (i < 3 ? 200.0 : 10.0);
        s.valid = ok;
        if (!ok) {
          ++counters.invalid;
          if (v != StreamCheck::Verdict::Accept) s.t_ns = meta.arrival_ns;
          s.wrench_tcp.setZero();
          s.pose_tcp.setZero();
        } else {
          ++counters.received;
        }
        sensor = s;
        if (ok) sensor_latency.add(meta.arrival_ns - m.t_ns);
      });
  bus.subscribe<d6lcm::arm_state_t>(prefix + "ARM_STATE", [this](const d6lcm::arm_state_t &m, const rt::RxMeta &meta) {
    if (!finite6(m.flange_pose_m_rad) || !finite6(m.flange_twist_mps_radps) || m.command_seq_applied < 0 ||
        m.mode < d6lcm::arm_state_t::MODE_IDLE || m.mode > d6lcm::arm_state_t::MODE_FAULT) {
      ++counters.invalid;
      return;
    }
    const auto v = arm_check_.check(m.seq, m.t_ns, meta.arrival_ns);
    if (v != StreamCheck::Verdict::Accept) {
      ++(v == StreamCheck::Verdict::Late ? counters.late : counters.invalid);
      return;
    }
    ++counters.received;
    arm.present = true;
    arm.t_ns = m.t_ns;
    arm.flange.pose = geometry::vec6_from(m.flange_pose_m_rad);
    arm.flange.twist = geometry::vec6_from(m.flange_twist_mps_radps);
    arm.command_seq_applied = static_cast<uint64_t>(m.command_seq_applied);
    arm.ok = m.mode != d6lcm::arm_state_t::MODE_ESTOP && m.mode != d6lcm::arm_state_t::MODE_FAULT;
  });
  bus.subscribe<d6lcm::gripper_state_t>(
      prefix + "GRIPPER_STATE", [this](const d6lcm::gripper_state_t &m, const rt::RxMeta &meta) {
        if (!std::isfinite(m.position_m) || !std::isfinite(m.force_n) || m.fault_code != 0) {
          ++counters.invalid;
          return;
        }
        const auto v = gripper_check_.check(m.seq, m.t_ns, meta.arrival_ns);
        if (v != StreamCheck::Verdict::Accept) {
          ++(v == StreamCheck::Verdict::Late ? counters.late : counters.invalid);
          return;
        }
        ++counters.received;
        gripper.present = true;
        gripper.t_ns = m.t_ns;
        gripper.position_m = m.position_m;
        gripper.force_n = m.force_n;
      });
}

std::string latency_text(const rt::Histogram &sensor, const rt::Histogram &command) {
  char b[160];
  std::snprintf(b, sizeof b, " sensor_latency_p50_us=%.0f sensor_latency_p99_us=%.0f command_latency_p50_us=%.0f command_latency_p99_us=%.0f",
                1e-3 * static_cast<double>(sensor.percentile_ns(0.5)), 1e-3 * static_cast<double>(sensor.percentile_ns(0.99)),
                1e-3 * static_cast<double>(command.percentile_ns(0.5)), 1e-3 * static_cast<double>(command.percentile_ns(0.99)));
  return b;
}

bool from_lcm(const d6lcm::teleop_setpoint_t &m, nodes::TeleopSetpoint &out) {
  if (m.seq <= 0) return false;
  out.seq = static_cast<uint64_t>(m.seq);
  out.source_time_ns = m.source_time_ns;
  out.dx_leader = geometry::vec6_from(m.dx_leader_m_rad);
  out.gripper_valid = m.gripper_valid;
  out.gripper_position_ref_m = m.gripper_position_ref_m;
  return true;
}

bool from_lcm(const d6lcm::teleop_feedback_t &m, nodes::TeleopFeedback &out) {
  if (m.seq <= 0) return false;
  out.seq = static_cast<uint64_t>(m.seq);
  out.source_time_ns = m.source_time_ns;
  out.wrench_ext = geometry::vec6_from(m.wrench_ext_n_nm);
  out.follower_tcp_pose = geometry::vec6_from(m.follower_tcp_pose_m_rad);
  out.gripper_force_n = m.gripper_force_n;
  out.gripper_position_m = m.gripper_position_m;
  return true;
}

d6lcm::teleop_setpoint_t to_lcm(const nodes::TeleopSetpoint &m) {
  d6lcm::teleop_setpoint_t o{};
  o.seq = static_cast<int64_t>(m.seq);
  o.source_time_ns = m.source_time_ns;
  geometry::vec6_to(m.dx_leader, o.dx_leader_m_rad);
  o.gripper_position_ref_m = m.gripper_position_ref_m;
  o.gripper_valid = m.gripper_valid;
  return o;
}

d6lcm::teleop_feedback_t to_lcm(const nodes::TeleopFeedback &m) {
  d6lcm::teleop_feedback_t o{};
  o.seq = static_cast<int64_t>(m.seq);
  o.source_time_ns = m.source_time_ns;
  geometry::vec6_to(m.wrench_ext, o.wrench_ext_n_nm);
  geometry::vec6_to(m.follower_tcp_pose, o.follower_tcp_pose_m_rad);
  o.gripper_force_n = m.gripper_force_n;
  o.gripper_position_m = m.gripper_position_m;
  return o;
}

d6lcm::arm_command_t to_lcm(const nodes::ArmCommandOut &c, int64_t t_ns) {
  d6lcm::arm_command_t o{};
  o.t_ns = t_ns;
  o.seq = static_cast<int64_t>(c.seq);
  geometry::vec6_to(c.flange_pose, o.flange_pose_target_m_rad);
  o.request = d6lcm::arm_command_t::REQUEST_NONE;
  return o;
}

d6lcm::gripper_command_t to_lcm(const nodes::GripperCommandOut &c, int64_t t_ns) {
  d6lcm::gripper_command_t o{};
  o.t_ns = t_ns;
  o.seq = static_cast<int64_t>(c.seq);
  o.mode = c.mode == nodes::GripperCommandOut::Mode::Force ? d6lcm::gripper_command_t::MODE_FORCE
                                                           : d6lcm::gripper_command_t::MODE_POSITION;
  o.position_target_m = c.position_target_m;
  o.force_target_n = c.force_target_n;
  o.force_limit_n = c.force_limit_n;
  return o;
}

void run_loop(const std::vector<rt::Bus *> &buses, int stop_fd, rt::PeriodicLoop &loop, int64_t tele_period_ns,
              const LoopHooks &h) {
  // The loop wakes for its own deadlines only (the tick, the teleop period,
  // the network model's next delivery) and then drains the buses: a 1 kHz
  // sample stream does not wake it a thousand times a second, and every
  // message keeps its arrival time (the kernel's stamp, rt::RxMeta). The
  // tick always runs on everything that arrived before it.
  std::vector<pollfd> fds;
  fds.push_back(pollfd{stop_fd, POLLIN, 0});
  int64_t next_tele = loop.next_ns();
  while (!rt::stop_requested()) {
    int64_t now = rt::now_ns();
    int64_t deadline = std::min(loop.next_ns(), next_tele);
    if (const auto a = h.next_arrival()) deadline = std::min(deadline, *a);
    const int64_t wait = std::max<int64_t>(0, deadline - now);
    timespec ts{static_cast<time_t>(wait / 1000000000LL), static_cast<long>(wait % 1000000000LL)};
    for (auto &f : fds) f.revents = 0;
    const int r = ppoll(fds.data(), fds.size(), &ts, nullptr);
    if (r < 0 && errno != EINTR) throw std::runtime_error(std::string("ppoll: ") + std::strerror(errno));
    for (rt::Bus *b : buses)
      if (b->handle(0) < 0) throw std::runtime_error("LCM handle failed on " + b->url());
    now = rt::now_ns();
    if (now >= loop.next_ns()) {
      loop.tick(now);
      h.tick(now);
    }
    if (now >= next_tele) {
      h.tele(now);
      next_tele += tele_period_ns;
      if (next_tele <= now) next_tele = now + tele_period_ns;  // never a burst after a stall
    }
    h.flush(now);
  }
}

}  // namespace d6::apps
