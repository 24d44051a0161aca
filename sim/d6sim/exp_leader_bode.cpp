/// @file exp_leader_bode.cpp
/// The experiment leader-bode (Fig. 9-10): the clamped leader's force response, swept.
#include "d6sim/experiment_common.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <utility>
#include <sstream>

#include "world/hand.hpp"

namespace d6sim {

using namespace detail;

Metrics run_leader_bode(const Params &p, const RunOptions &o) {
  const double amp = p.num("leader_bode.amplitude_n");
  SessionConfig sc = session_config(o, o.seed);
  sc.leader = true;
  sc.leader_clamped = true;
  const SweepResult r = run_sweep(
      p, o, "leader_bode.", sc, {"t_s", "reference_n", "received_n", "filtered_n", "measured_n", "flange_z_mm"},
      [amp](Session &s, double f) {
        // The follower side injects W^F_ext = −A·sin so that the leader reference
        // ᵀW^L_d = −W^F_ext (coupling.hpp) is +A·sin along tool z.
        s.follower_wrench_source = [=](double t) {
          Vec6 w = Vec6::Zero();
          w[2] = -amp * std::sin(2 * M_PI * f * t);
          return w;
        };
        SweepProbe pr;
        pr.reference = [=](double t) { return amp * std::sin(2 * M_PI * f * t); };
        pr.output = [&s] { return s.leader()->sample().wrench_tcp[2]; };
        pr.trace_row = [&s, pr](double t) {
          return std::vector<double>{t, pr.reference(t), -s.leader_reference_held()[2],
                                     s.leader_ctl().last().reference_filtered[2], s.leader()->sample().wrench_tcp[2],
                                     1e3 * s.leader()->flange_pose()[2]};
        };
        return pr;
      },
      &Session::leader_faults);
  Metrics m;
  common_metrics(m, "leader-bode", p, o);
  m.num("B_z", p.vec6("leader.B")[2]);
  {
    // The Delta6's z stiffness at neutral (central difference of d6_wrench∘d6_ik)
    // and the admittance loop's crossover k_z/B_z (sim/README.md).
    const d6_params_t d6 = delta6_params(p);
    Vec6 a = neutral_pose(d6), b = a;
    a[2] += 1e-4;
    b[2] -= 1e-4;
    const double kz = (spring_state(d6, a.data()).wrench_tcp[2] - spring_state(d6, b.data()).wrench_tcp[2]) / 2e-4;
    m.num("delta6_kz_npm", kz);
    m.num("crossover_hz", kz / p.vec6("leader.B")[2] / (2 * M_PI));
  }
  m.num("notch_enabled", p.flag("leader.notch.enabled") ? 1 : 0);
  double gpk, fpk;
  bode_peak(r.bode, gpk, fpk);
  m.num("peak_gain_db", gpk);
  m.num("peak_freq_hz", fpk);
  bode_sweep_metrics(m, o, r);
  sweep_plots(o, "leader admittance z: measured W^L vs injected reference (net " + o.net + ")",
              "leader, 1.5 Hz excitation (net " + o.net + ")", "F_z (N)",
              {{2, "injected reference"}, {3, "received (after network)"}, {5, "measured leader W_z"}});
  return m;
}

}  // namespace d6sim
