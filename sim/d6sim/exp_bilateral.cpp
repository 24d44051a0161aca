/// @file exp_bilateral.cpp
/// The experiment bilateral (Fig. 15-16): the operator's hand drives the leader into contact, drag, lift.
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

BilateralHand bilateral_hand(const Params &p, const Vec6 &x0) {
  const std::string e = "bilateral.";
  const double plate = p.num(e + "plate_depth_m"), press = p.num(e + "press_force_n"), drag = p.num(e + "drag_m");
  const double ta = p.num(e + "approach_s"), tp = p.num(e + "press_s"), td = p.num(e + "drag_s"),
               tl = p.num(e + "lift_s"), trest = p.num(e + "rest_s");
  const int reps = static_cast<int>(p.num(e + "repeats"));
  if (reps < 1 || reps > 20) throw ConfigError(e + "repeats must be in 1..20");
  const HandParams hp = hand_params(p);
  // The operator's hand target: down to where, with the hand's own stiffness
  // in series with the follower's K_z, the static contact force is press_force;
  // hold, drag along x, lift, come back; repeated.
  const double Kz = p.vec6("follower.K")[2];
  const double depth = plate + press * (1.0 / hp.k_npm + 1.0 / Kz);
  std::vector<Trajectory::Waypoint> w;
  auto at = [&](double dx, double dz) {
    Vec6 v = x0;
    v[0] += dx;
    v[2] += dz;
    return v;
  };
  double t = 0.5;
  w.push_back({0.0, at(0, 0)});
  w.push_back({t, at(0, 0)});
  std::vector<TimeWindow> drags;
  for (int r = 0; r < reps; ++r) {
    w.push_back({t += ta, at(0, depth)});
    w.push_back({t += tp, at(0, depth)});
    const double d0 = t;
    w.push_back({t += td, at(drag, depth)});
    drags.push_back({d0 + 0.3 * td, t});
    w.push_back({t += tl, at(drag, 0)});
    w.push_back({t += trest, at(0, 0)});
  }
  return BilateralHand{Trajectory(w), drags, depth};
}

Metrics run_bilateral(const Params &p, const RunOptions &o) {
  const double plate = p.num("bilateral.plate_depth_m");
  const int reps = static_cast<int>(p.num("bilateral.repeats"));
  const HandParams hp = hand_params(p);
  SessionConfig sc = session_config(o, o.seed);
  sc.leader = true;
  sc.follower = true;
  sc.follower_plate_depth_m = plate;
  Session s(p, sc);
  const Vec6 x0 = s.leader()->tcp_pose();
  const BilateralHand bh = bilateral_hand(p, x0);
  const Trajectory &hand = bh.trajectory;
  const double t_end = hand.duration_s() + 0.5;
  Vec6 fhand = Vec6::Zero();
  s.before_step = [&](Session &ss) {
    const double tt = ss.t_s();
    fhand = hand_wrench(hp, hand.pose(tt), hand.rate(tt), ss.leader()->tcp_pose(), ss.leader()->tcp_twist());
    ss.leader()->set_external_wrench(fhand);
  };
  const Vec6 xf0 = s.follower()->tcp_pose();
  Trace tr({"t_s", "dz_L_mm", "dz_F_mm", "dx_L_mm", "dx_F_mm", "F_hand_z_n", "W_L_z_n", "F_ext_F_z_n", "P_sum_w",
            "E_sum_j", "P_hand_w", "P_env_w"});
  BilateralScore score(bh.drag_windows_s);
  const double dt = s.world().dt_s();
  while (s.t_s() < t_end - 1e-9) {
    s.step();
    const double tt = s.t_s();
    const Vec6 vl = s.leader()->tcp_twist(), vf = s.follower()->tcp_twist();
    const double Ph = fhand.dot(vl);
    const double Pe = s.follower()->contact_wrench().dot(vf);
    score.add_power(Ph, Pe, dt);
    const double Fext = s.follower()->sample().wrench_tcp[2];
    const double WL = s.leader()->sample().wrench_tcp[2];
    score.add_force(tt, Fext, WL, -s.follower()->contact_wrench()[2]);
    if (s.world().t_ns() % 10000000 == 0)
      tr.row({tt, 1e3 * (s.leader()->tcp_pose()[2] - x0[2]), 1e3 * (s.follower()->tcp_pose()[2] - xf0[2]),
              1e3 * (s.leader()->tcp_pose()[0] - x0[0]), 1e3 * (s.follower()->tcp_pose()[0] - xf0[0]), fhand[2], WL,
              Fext, Ph + Pe, score.energy_j(), Ph, Pe});
  }
  Metrics m;
  common_metrics(m, "bilateral", p, o);
  score.write(m);
  m.num("hand_depth_m", bh.depth_m);
  m.num("packets_sent", static_cast<double>(s.packets_sent()));
  m.num("packets_lost", static_cast<double>(s.packets_lost()));
  m.num("leader_faults", static_cast<double>(s.leader_faults()));
  m.num("follower_faults", static_cast<double>(s.follower_faults()));
  m.num("leader_watchdog_timeouts", static_cast<double>(s.leader_watchdog_timeouts()));
  m.num("follower_watchdog_timeouts", static_cast<double>(s.follower_watchdog_timeouts()));
  m.num("ik_failures", static_cast<double>(s.leader()->ik_failures() + s.follower()->ik_failures()));
  m.num("invalid_samples", static_cast<double>(s.leader()->invalid_samples() + s.follower()->invalid_samples()));
  tr.write(path(o, "bilateral.csv"));
  if (o.plots) {
    const std::string c = path(o, "bilateral.csv");
    plot_png(path(o, "bilateral.png"), "bilateral contact, drag, lift x" + std::to_string(reps) + " (net " + o.net + ")",
             "t (s)",
             {{"z (mm)", {{c, 1, 2, "dz leader", "lines"}, {c, 1, 3, "dz follower", "lines"}}, false, ""},
              {"x (mm)", {{c, 1, 4, "dx leader", "lines"}, {c, 1, 5, "dx follower", "lines"}}, false, ""},
              {"force z (N)",
               {{c, 1, 7, "-F_hand,z (leader Delta6)", "lines", 1, "(-$7)"},
                {c, 1, 8, "F_ext,z (follower Delta6)", "lines"}},
               false,
               ""}});
    plot_png(path(o, "energy.png"), "power and energy (net " + o.net + ")", "t (s)",
             {{"P_sum (W)", {{c, 1, 9, "P_sum", "lines"}}, false, ""},
              {"E_sum (J)", {{c, 1, 10, "E_sum", "lines"}}, false, ""}});
  }
  return m;
}

}  // namespace d6sim
