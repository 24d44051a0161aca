// sim_realtime_factor: simulated seconds per wall second for the two-arm
// bilateral world (both rigs in ODE at 1 kHz, Delta6 springs and sensing,
// both controllers at 150 Hz, teleop at 50 Hz through the Table I "poor"
// network, the hand model, a plate contact). Median of 7 runs of 10 simulated
// seconds each, the hand pressing the leader so the follower is in contact.
#include <algorithm>
#include <cstdio>

#include "d6_bench.h"
#include "d6sim/config.hpp"
#include "d6sim/session.hpp"
#include "world/hand.hpp"

int main() {
  using namespace d6sim;
  const Params p = Params::load_file(D6SIM_DEFAULT_PARAMS);
  const int runs = 7;
  const double sim_s = 10.0;
  double rf[runs];
  for (int r = 0; r < runs; ++r) {
    SessionConfig sc;
    sc.leader = true;
    sc.follower = true;
    sc.follower_plate_depth_m = 0.03;
    sc.net = "poor";
    sc.seed = static_cast<uint64_t>(r + 1);
    Session s(p, sc);
    HandParams hp;
    const Vec6 x0 = s.leader()->tcp_pose();
    Vec6 down = x0;
    down[2] += 0.045;
    Vec6 drag = down;
    drag[0] += 0.05;
    const Trajectory hand({{0.0, x0}, {3.0, down}, {6.0, drag}, {sim_s, x0}});
    s.before_step = [&](Session &ss) {
      const double t = ss.t_s();
      ss.leader()->set_external_wrench(
          hand_wrench(hp, hand.pose(t), hand.rate(t), ss.leader()->tcp_pose(), ss.leader()->tcp_twist()));
    };
    const int64_t t0 = d6_bench_now_ns();
    s.run_until(sim_s);
    const int64_t t1 = d6_bench_now_ns();
    rf[r] = sim_s / (1e-9 * static_cast<double>(t1 - t0));
    d6_bench_sink(s.follower()->contact_wrench()[2]);
  }
  d6_bench_report("sim_realtime_factor", d6_bench_median(rf, runs), "sim_s/wall_s", 1, runs);
  return 0;
}
