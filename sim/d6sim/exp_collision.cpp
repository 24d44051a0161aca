/// @file exp_collision.cpp
/// The experiment collision (Fig. 13-14): the follower descends onto a plate.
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

Metrics run_collision(const Params &p, const RunOptions &o) {
  const std::string e = "collision.";
  const double plate = p.num(e + "plate_depth_m"), target = p.num(e + "target_depth_m");
  const double v = p.num(e + "velocity");
  const double hold = p.num(e + "hold_s");
  if (!(v > 0)) throw ConfigError(e + "velocity must be > 0");
  if (!(target > plate) || !(plate > 0)) throw ConfigError(e + "target_depth_m must exceed plate_depth_m > 0");
  SessionConfig sc = session_config(o, o.seed);
  sc.follower = true;
  sc.follower_plate_depth_m = plate;
  Session s(p, sc);
  const Vec6 x0 = s.follower_tcp0();
  const double t0 = 0.5;
  s.follower_local_target = [=](double t) {
    Vec6 x = x0;
    x[2] += std::clamp(v * (t - t0), 0.0, target);
    return x;
  };
  const double K = p.vec6("follower.K")[2], B = p.vec6("follower.B")[2];
  const double t_end = t0 + target / v + hold;
  Trace tr({"t_s", "z_d_mm", "z_mm", "z_err_mm", "F_meas_n", "F_ref_n", "F_err_n", "F_contact_n"});
  std::vector<double> T, zerr, zerr_m, fmeas, fref, fcont, vel;
  double t_contact = -1;
  while (s.t_s() < t_end - 1e-9) {
    s.step();
    const double t = s.t_s();
    const double zd = s.follower_local_target(t)[2] - x0[2];
    const double z = s.follower()->tcp_pose()[2] - x0[2];
    const auto &c = s.follower_ctl().last();
    // Signs along the descent direction: z_err = z_d − z, forces as pushed onto the plate.
    const double Fm = -s.follower()->sample().wrench_tcp[2];
    const double Fr = -c.wrench_reference[2];
    const double Fc = -s.follower()->contact_wrench()[2];
    if (t_contact < 0 && Fc > 0.05) t_contact = t;
    T.push_back(t);
    zerr.push_back(zd - z);
    zerr_m.push_back(c.tcp_target[2] - c.tcp_pose[2]);  // the controller's own z_d - z at its last tick
    fmeas.push_back(Fm);
    fref.push_back(Fr);
    fcont.push_back(Fc);
    vel.push_back(c.velocity_error[2]);
    if (s.world().t_ns() % 2000000 == 0)
      tr.row({t, 1e3 * zd, 1e3 * z, 1e3 * (zd - z), Fm, Fr, -c.wrench_error[2], Fc});
  }
  auto mean_over = [&](const std::vector<double> &y, double a, double b) {
    double sum = 0;
    int n = 0;
    for (size_t i = 0; i < T.size(); ++i)
      if (T[i] >= a && T[i] <= b) sum += y[i], ++n;
    return n ? sum / n : NAN;
  };
  const double tc_nominal = t0 + plate / v;
  const double tc = t_contact > 0 ? t_contact : tc_nominal;
  // Pre-contact plateau: the second half of the free descent.
  const double pa = t0 + 0.5 * (tc - t0), pb = tc - 0.05;
  // When the Delta6 feels the plate: the first sample after the start of the
  // plateau (past the start-up transient) with 0.25 N of measured push; -1 if none.
  double t_contact_measured = -1;
  for (size_t i = 0; i < T.size(); ++i)
    if (T[i] >= pa && fmeas[i] > 0.25) {
      t_contact_measured = T[i];
      break;
    }
  const double pre_ref = mean_over(fref, pa, pb);
  const double pre_zerr = mean_over(zerr_m, pa, pb);
  const double steady_f = mean_over(fmeas, t_end - 1.0, t_end);
  const double steady_z = mean_over(zerr, t_end - 1.0, t_end);
  double fmax = 0;
  for (size_t i = 0; i < T.size(); ++i)
    if (T[i] >= tc) fmax = std::max(fmax, fmeas[i]);
  // Settling of the force error after impact: first time |F − F_ss| stays within 5 %.
  double t_settle = NAN;
  for (size_t i = T.size(); i-- > 0;) {
    if (T[i] < tc) break;
    if (std::fabs(fmeas[i] - steady_f) > 0.05 * std::fabs(steady_f)) {
      t_settle = T[i] - tc;
      break;
    }
  }
  Metrics m;
  common_metrics(m, "collision", p, o);
  m.num("velocity_mps", v);
  m.num("contact_time_s", t_contact);
  m.num("contact_time_measured_s", t_contact_measured);
  m.num("precontact_force_n", pre_ref);
  m.num("precontact_z_err_m", pre_zerr);
  m.num("precontact_z_err_true_m", mean_over(zerr, pa, pb));
  m.num("precontact_force_pred_n", K * pre_zerr + B * v);      // the paper's printed F = K z_err + B z'_d
  m.num("precontact_force_eq5_n", K * pre_zerr - B * v);       // eq. 5 along the descent: K z_err - B z'
  m.num("precontact_velocity_mps", mean_over(vel, pa, pb));     // the controller's filtered z' (e_v)
  m.num("precontact_force_pred_k_only_n", K * pre_zerr);
  m.num("precontact_force_measured_n", mean_over(fmeas, pa, pb));
  m.num("steady_force_n", steady_f);
  m.num("steady_z_err_m", steady_z);
  m.num("stiffness_recovered_npm", steady_f / steady_z);
  m.num("stiffness_error_pct", 100.0 * (steady_f / steady_z - K) / K);
  m.num("force_overshoot_n", std::max(0.0, fmax - steady_f));
  m.num("force_settle_5pct_s", t_settle);
  m.num("controller_faults", static_cast<double>(s.follower_faults()));
  m.num("ik_failures", static_cast<double>(s.follower()->ik_failures()));
  m.num("invalid_samples", static_cast<double>(s.follower()->invalid_samples()));
  // Control steps the follower node held on an invalid sample (nothing moves).
  m.num("sensor_holds", static_cast<double>(s.follower_node().counters().sensor_invalid));
  tr.write(path(o, "collision.csv"));
  if (o.plots) {
    const std::string c = path(o, "collision.csv");
    std::ostringstream title, plate_mm, plate_title;
    title << "follower collision at " << v << " m/s";
    // The plate's surface, a constant of the run (descent positive, as z).
    plate_mm << "(" << format_double(1e3 * plate) << ")";
    plate_title << "plate surface (" << 1e3 * plate << " mm)";
    plot_png(path(o, "collision.png"), title.str(), "t (s)",
             {{"z (mm)",
               {{c, 1, 2, "z_d", "lines"},
                {c, 1, 3, "z", "lines"},
                {c, 1, 2, plate_title.str(), "lines dt 2 lw 1 lc rgb '#555555'", 1, plate_mm.str()}},
               false,
               ""},
              {"z_err (mm)", {{c, 1, 4, "z_err = z_d - z", "lines"}}, false, ""},
              {"force along descent (N)",
               {{c, 1, 5, "measured (Delta6)", "lines"},
                {c, 1, 6, "impedance reference K e_p + B e_v", "lines"},
                {c, 1, 7, "force error", "lines"}},
               false,
               ""}});
  }
  return m;
}

}  // namespace d6sim
