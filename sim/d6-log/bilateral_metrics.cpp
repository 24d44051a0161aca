#include "bilateral_metrics.hpp"

#include <cmath>

#include "d6lcm/delta6_sample_t.hpp"
#include "d6lcm/sim_truth_t.hpp"
#include "d6sim/analysis.hpp"
#include "d6sim/experiments.hpp"
#include "log_reader.hpp"

namespace d6log {

namespace {

double dot6(const double a[6], const double b[6]) {
  double s = 0;
  for (int i = 0; i < 6; ++i) s += a[i] * b[i];
  return s;
}

bool finite6(const double a[6]) {
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(a[i])) return false;
  return true;
}

}  // namespace

d6sim::Metrics bilateral_metrics_from_log(const std::string &path, const d6sim::Params &p,
                                          const BilateralLogOptions &o) {
  const d6sim::BilateralHand hand = d6sim::bilateral_hand(p, d6sim::Vec6::Zero());
  d6sim::BilateralScore score(hand.drag_windows_s);
  const std::string lt = o.leader_prefix + "SIM_TRUTH", ft = o.follower_prefix + "SIM_TRUTH";
  const std::string ls = o.leader_prefix + "DELTA6_SAMPLE", fs = o.follower_prefix + "DELTA6_SAMPLE";
  LogReader log(path);
  Event e;
  uint64_t n_lt = 0, n_ft = 0, n_ls = 0, n_fs = 0, bad = 0, invalid_samples = 0;
  // The latest of each stream.
  bool have_l = false, hand_active = false;
  int64_t l_t_ns = 0, l_sim_ns = -1, f_sim_ns = -1;
  double hand_t = 0;
  double wl_z = NAN, fext_z = NAN;
  double t_first = NAN, t_last = NAN;
  while (log.next(e)) {
    if (e.channel == lt) {
      d6lcm::sim_truth_t m{};
      if (!decode_as(e.data, m) || m.side != "leader" || !finite6(m.hand_wrench_n_nm) || !finite6(m.tcp_twist_mps_radps)) {
        ++bad;
        continue;
      }
      ++n_lt;
      if (m.hand_active && l_sim_ns >= 0 && m.sim_t_ns > l_sim_ns)
        score.add_power(dot6(m.hand_wrench_n_nm, m.tcp_twist_mps_radps), 0.0, 1e-9 * static_cast<double>(m.sim_t_ns - l_sim_ns));
      l_sim_ns = m.sim_t_ns;
      have_l = true;
      hand_active = m.hand_active;
      hand_t = m.hand_time_s;
      l_t_ns = m.t_ns;
    } else if (e.channel == ft) {
      d6lcm::sim_truth_t m{};
      if (!decode_as(e.data, m) || m.side != "follower" || !finite6(m.contact_wrench_n_nm) ||
          !finite6(m.tcp_twist_mps_radps)) {
        ++bad;
        continue;
      }
      ++n_ft;
      const int64_t prev = f_sim_ns;
      f_sim_ns = m.sim_t_ns;
      if (!have_l || !hand_active || prev < 0 || m.sim_t_ns <= prev) continue;
      score.add_power(0.0, dot6(m.contact_wrench_n_nm, m.tcp_twist_mps_radps), 1e-9 * static_cast<double>(m.sim_t_ns - prev));
      if (!std::isfinite(wl_z) || !std::isfinite(fext_z)) continue;
      // The follower's step on the hand's clock: the leader's hand time plus the wall time since.
      const double t = hand_t + 1e-9 * static_cast<double>(m.t_ns - l_t_ns);
      if (std::isfinite(t_last) && t < t_last) continue;  // keep the time axis increasing
      if (!std::isfinite(t_first)) t_first = t;
      t_last = t;
      score.add_force(t, fext_z, wl_z, -m.contact_wrench_n_nm[2]);
    } else if (e.channel == ls || e.channel == fs) {
      d6lcm::delta6_sample_t m{};
      if (!decode_as(e.data, m)) {
        ++bad;
        continue;
      }
      const bool leader = e.channel == ls;
      ++(leader ? n_ls : n_fs);
      if (!m.valid || !finite6(m.wrench_tcp_n_nm)) {
        ++invalid_samples;
        continue;  // an invalid sample is never used
      }
      (leader ? wl_z : fext_z) = m.wrench_tcp_n_nm[2];
    }
  }
  if (n_lt == 0) throw LogError(path + ": no leader truth on " + lt);
  if (n_ft == 0) throw LogError(path + ": no follower truth on " + ft);
  d6sim::Metrics m;
  m.str("experiment", "bilateral");
  m.str("source", "multi-process log");
  m.str("log", path);
  score.write(m);
  m.num("hand_depth_m", hand.depth_m);
  m.num("hand_time_first_s", t_first);
  m.num("hand_time_last_s", t_last);
  m.num("leader_truth_msgs", static_cast<double>(n_lt));
  m.num("follower_truth_msgs", static_cast<double>(n_ft));
  m.num("leader_samples", static_cast<double>(n_ls));
  m.num("follower_samples", static_cast<double>(n_fs));
  m.num("invalid_samples", static_cast<double>(invalid_samples));
  m.num("undecodable_msgs", static_cast<double>(bad));
  m.num("log_truncated", log.truncated() ? 1 : 0);
  return m;
}

}  // namespace d6log
