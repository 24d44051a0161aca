/// @file exp_follower_bode.cpp
/// The experiment follower-bode (Fig. 12): the free-space follower's position response, swept.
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

Metrics run_follower_bode(const Params &p, const RunOptions &o) {
  const double amp = p.num("follower_bode.amplitude_m");
  SessionConfig sc = session_config(o, o.seed);
  sc.follower = true;
  const SweepResult r = run_sweep(
      p, o, "follower_bode.", sc, {"t_s", "reference_mm", "received_mm", "tcp_z_mm"},
      [amp](Session &s, double f) {
        s.leader_motion_source = [=](double t) {
          Vec6 dx = Vec6::Zero();
          dx[2] = amp * std::sin(2 * M_PI * f * t);
          return dx;
        };
        const double z0 = s.follower()->tcp_pose()[2];
        SweepProbe pr;
        pr.reference = [=](double t) { return amp * std::sin(2 * M_PI * f * t); };
        pr.output = [&s, z0] { return s.follower()->tcp_pose()[2] - z0; };
        pr.trace_row = [&s, pr](double t) {
          return std::vector<double>{t, 1e3 * pr.reference(t), 1e3 * s.follower_increment_held()[2],
                                     1e3 * pr.output()};
        };
        return pr;
      },
      &Session::follower_faults);
  Metrics m;
  common_metrics(m, "follower-bode", p, o);
  bode_sweep_metrics(m, o, r);
  sweep_plots(o, "follower impedance z: TCP vs leader-side reference (net " + o.net + ")",
              "follower, 1.5 Hz reference (net " + o.net + ")", "z (mm)",
              {{2, "leader-side reference"}, {3, "received (after network)"}, {4, "follower TCP"}});
  return m;
}

}  // namespace d6sim
