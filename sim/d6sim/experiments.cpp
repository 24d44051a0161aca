#include "d6sim/experiments.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <utility>
#include <sstream>

#include "d6sim/analysis.hpp"
#include "d6sim/session.hpp"
#include "world/hand.hpp"

namespace d6sim {

namespace {

void common_metrics(Metrics &m, const std::string &name, const Params &p, const RunOptions &o) {
  m.str("experiment", name);
  m.str("net", o.net);
  m.num("seed", static_cast<double>(o.seed));
  m.strs("overrides", p.overrides());
}

std::string path(const RunOptions &o, const std::string &f) { return o.out_dir + "/" + f; }

/// Measurement window for frequency f: a whole number of periods, at least
/// `cycles` and at least min_s long.
double window_s(double f, double cycles, double min_s) {
  const double T = 1.0 / f;
  return std::max(cycles, std::ceil(min_s / T)) * T;
}

/// Peak of a sampled Bode gain curve, refined by a parabola through the
/// maximum and its neighbours in log f.
void bode_peak(const std::vector<BodePoint> &b, double &g_pk, double &f_pk) {
  size_t k = 0;
  for (size_t i = 1; i < b.size(); ++i)
    if (b[i].gain_db > b[k].gain_db) k = i;
  g_pk = b[k].gain_db;
  f_pk = b[k].f_hz;
  if (k == 0 || k + 1 >= b.size()) return;
  const double x0 = std::log(b[k - 1].f_hz), x1 = std::log(b[k].f_hz), x2 = std::log(b[k + 1].f_hz);
  const double y0 = b[k - 1].gain_db, y1 = b[k].gain_db, y2 = b[k + 1].gain_db;
  const double d = (x0 - x1) * (x0 - x2) * (x1 - x2);
  const double A = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d;
  const double B = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d;
  if (A >= 0) return;
  const double xv = -B / (2 * A);
  if (xv < x0 || xv > x2) return;
  const double C = y1 - A * x1 * x1 - B * x1;
  g_pk = A * xv * xv + B * xv + C;
  f_pk = std::exp(xv);
}

void bode_metrics(Metrics &m, const std::vector<BodePoint> &b) {
  std::vector<double> f, g, ph;
  for (const auto &x : b) {
    f.push_back(x.f_hz);
    g.push_back(x.gain_db);
    ph.push_back(x.phase_deg);
  }
  m.arr("freq_hz", f);
  m.arr("gain_db", g);
  m.arr("phase_deg", ph);
}

void write_bode_csv(const std::string &file, const std::vector<BodePoint> &b) {
  Trace t({"freq_hz", "gain_db", "phase_deg"});
  for (const auto &x : b) t.row({x.f_hz, x.gain_db, x.phase_deg});
  t.write(file);
}

/// The session set-up every experiment shares: network condition, seed and
/// the interrupt flag of the run.
SessionConfig session_config(const RunOptions &o, uint64_t seed) {
  SessionConfig sc;
  sc.net = o.net;
  sc.seed = seed;
  sc.stop = o.stop;
  return sc;
}

/// What one sweep frequency's session exposes to the sweep.
struct SweepProbe {
  std::function<double(double t_s)> reference;              ///< the injected sinusoid
  std::function<double()> output;                           ///< the measured response
  std::function<std::vector<double>(double t_s)> trace_row;  ///< a row of time_1p5hz.csv
};
/// Installs the excitation at f_hz in a fresh session and names what to measure.
using SweepSetup = std::function<SweepProbe(Session &, double f_hz)>;

struct SweepResult {
  std::vector<BodePoint> bode;  ///< phase unwrapped
  double trace_freq_hz = 0;     ///< the frequency of time_1p5hz.csv
  uint64_t sent = 0, lost = 0, faults = 0, timeouts = 0;
};

/// A sinusoidal sweep read from `prefix` (freqs_hz, settle_s, cycles,
/// min_measure_s): for each frequency a fresh session (base, seed
/// o.seed·1000 + i) runs through the settle time and a whole number of periods
/// (window_s); the first harmonic of output over reference after settling is
/// one Bode point. The frequency nearest 1.5 Hz also writes time_1p5hz.csv
/// (a row every 5 ms; Fig. 10/12 bottom).
SweepResult run_sweep(const Params &p, const RunOptions &o, const std::string &prefix, SessionConfig base,
                      const std::vector<std::string> &trace_columns, const SweepSetup &setup,
                      uint64_t (Session::*faults)() const) {
  const double settle = p.num(prefix + "settle_s"), cycles = p.num(prefix + "cycles");
  const double min_s = p.num(prefix + "min_measure_s");
  std::vector<double> freqs = p.list(prefix + "freqs_hz");
  std::sort(freqs.begin(), freqs.end());
  if (freqs.empty() || freqs.front() <= 0) throw ConfigError(prefix + "freqs_hz: need positive frequencies");
  size_t k15 = 0;
  for (size_t i = 0; i < freqs.size(); ++i)
    if (std::fabs(freqs[i] - 1.5) < std::fabs(freqs[k15] - 1.5)) k15 = i;
  SweepResult r;
  r.trace_freq_hz = freqs[k15];
  for (size_t i = 0; i < freqs.size(); ++i) {
    const double f = freqs[i];
    SessionConfig sc = base;
    sc.seed = o.seed * 1000 + i;
    Session s(p, sc);
    const SweepProbe pr = setup(s, f);
    const double t1 = settle + window_s(f, cycles, min_s);
    std::vector<double> tt, ref, meas;
    Trace tr(trace_columns);
    while (s.t_s() < t1 - 1e-9) {
      s.step();
      const double t = s.t_s();
      if (t > settle + 1e-9) {
        tt.push_back(t);
        ref.push_back(pr.reference(t));
        meas.push_back(pr.output());
      }
      if (i == k15 && (s.world().t_ns() % 5000000) == 0) tr.row(pr.trace_row(t));
    }
    const auto H = first_harmonic(tt, meas, f) / first_harmonic(tt, ref, f);
    r.bode.push_back(bode_point(f, H));
    if (i == k15) tr.write(path(o, "time_1p5hz.csv"));
    r.lost += s.packets_lost();
    r.sent += s.packets_sent();
    r.faults += (s.*faults)();
    r.timeouts += s.leader_watchdog_timeouts() + s.follower_watchdog_timeouts();
  }
  unwrap_phase(r.bode);
  return r;
}

/// What both Bode experiments report: the arrays, the 1.5 Hz point, the
/// −3 dB bandwidth, the network and fault counts; writes bode.csv.
void bode_sweep_metrics(Metrics &m, const RunOptions &o, const SweepResult &r) {
  const std::vector<BodePoint> &bode = r.bode;
  bode_metrics(m, bode);
  m.num("gain_db_at_1p5hz", interp_gain_db(bode, 1.5));
  m.num("phase_deg_at_1p5hz", interp_phase_deg(bode, 1.5));
  m.num("delay_ms_at_1p5hz", delay_s_from_phase(bode, 1.5) * 1e3);
  m.num("bandwidth_3db_hz", bandwidth_3db_hz(bode));
  m.num("time_trace_freq_hz", r.trace_freq_hz);
  m.num("packets_sent", static_cast<double>(r.sent));
  m.num("packets_lost", static_cast<double>(r.lost));
  m.num("controller_faults", static_cast<double>(r.faults));
  m.num("watchdog_timeouts", static_cast<double>(r.timeouts));
  write_bode_csv(path(o, "bode.csv"), bode);
}

/// bode.png (gain and phase) and time_1p5hz.png (the named columns of
/// time_1p5hz.csv against t).
void sweep_plots(const RunOptions &o, const std::string &bode_title, const std::string &trace_title,
                 const std::string &ylabel, const std::vector<std::pair<int, std::string>> &columns) {
  if (!o.plots) return;
  Panel g{"gain (dB)", {{path(o, "bode.csv"), 1, 2, "gain", "linespoints"}}, true, ""};
  Panel ph{"phase (deg)", {{path(o, "bode.csv"), 1, 3, "phase", "linespoints"}}, true, ""};
  plot_png(path(o, "bode.png"), bode_title, "frequency (Hz)", {g, ph});
  const std::string c = path(o, "time_1p5hz.csv");
  Panel tp{ylabel, {}, false, ""};
  for (const auto &col : columns) tp.curves.push_back({c, 1, col.first, col.second, "lines"});
  plot_png(path(o, "time_1p5hz.png"), trace_title, "t (s)", {tp});
}

}  // namespace

// ------------------------------------------------------------ leader-bode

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

// ------------------------------------------------------------ follower-bode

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

// ------------------------------------------------------------ collision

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
    std::ostringstream title;
    title << "follower collision at " << v << " m/s";
    plot_png(path(o, "collision.png"), title.str(), "t (s)",
             {{"z (mm)", {{c, 1, 2, "z_d", "lines"}, {c, 1, 3, "z", "lines"}}, false, ""},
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

// ------------------------------------------------------------ bilateral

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

// ------------------------------------------------------------ calibrate-leader

Metrics run_calibrate_leader(const Params &p, const RunOptions &o) {
  const std::string c = "calibration.";
  const double g_t = p.num(c + "target_peak_db"), f_t = p.num(c + "target_peak_hz");
  const auto delays = p.list(c + "delay_s"), bws = p.list(c + "bandwidth_hz");
  Params q = p;
  q.set("leader.B.z", format_double(p.num(c + "B_z")));
  q.set("leader.notch.enabled", "false");
  std::string fl = "[";
  for (double f : p.list(c + "freqs_hz")) fl += (fl.size() > 1 ? "," : "") + format_double(f);
  q.set("leader_bode.freqs_hz", fl + "]");
  RunOptions ro = o;
  ro.net = "local";
  ro.plots = false;
  ro.out_dir = o.out_dir + "/grid";
  make_dirs(ro.out_dir);
  Trace grid({"delay_s", "bandwidth_hz", "peak_gain_db", "peak_freq_hz", "cost"});
  double best = INFINITY, bd = NAN, bb = NAN, bg = NAN, bf = NAN;
  auto evaluate = [&](double d, double b) {
    Params r = q;
    r.set("leader.arm.delay_s", format_double(d));
    r.set("leader.arm.bandwidth_hz", format_double(b));
    const Metrics m = run_leader_bode(r, ro);
    const double g = m.get("peak_gain_db"), f = m.get("peak_freq_hz");
    // 1 dB of peak gain weighs as much as 0.1 octave of peak frequency.
    const double cost = std::pow(g - g_t, 2) + std::pow(std::log2(f / f_t) / 0.1, 2);
    grid.row({d, b, g, f, cost});
    if (cost < best) best = cost, bd = d, bb = b, bg = g, bf = f;
  };
  // Coarse grid, then a finer grid of half and quarter steps around the best point.
  for (double d : delays)
    for (double b : bws) evaluate(d, b);
  const double sd = delays.size() > 1 ? (delays.back() - delays.front()) / (delays.size() - 1) : 0.01;
  const double d0 = bd, b0 = bb;
  size_t kb = 0;
  for (size_t i = 0; i < bws.size(); ++i)
    if (bws[i] == b0) kb = i;
  const double sb = bws.size() > 1 ? (bws[std::min(kb + 1, bws.size() - 1)] - bws[kb > 0 ? kb - 1 : 0]) / 2 : 0.5;
  for (double fd : {-0.5, -0.25, 0.0, 0.25, 0.5})
    for (double fb : {-0.5, -0.25, 0.0, 0.25, 0.5}) {
      const double d = std::round((d0 + fd * sd) * 1e4) / 1e4, b = std::round((b0 + fb * sb) * 1e3) / 1e3;
      if ((fd != 0.0 || fb != 0.0) && d >= 0 && b > 0) evaluate(d, b);
    }
  grid.write(path(o, "calibration_grid.csv"));
  Metrics m;
  common_metrics(m, "calibrate-leader", p, o);
  m.num("target_peak_gain_db", g_t);
  m.num("target_peak_freq_hz", f_t);
  m.num("best_delay_s", bd);
  m.num("best_bandwidth_hz", bb);
  m.num("best_peak_gain_db", bg);
  m.num("best_peak_freq_hz", bf);
  m.num("best_cost", best);
  m.num("damping_ratio", p.num("leader.arm.damping_ratio"));
  m.num("params_delay_s", p.num("leader.arm.delay_s"));
  m.num("params_bandwidth_hz", p.num("leader.arm.bandwidth_hz"));
  m.num("params_match", std::fabs(bd - p.num("leader.arm.delay_s")) < 1e-9 &&
                                std::fabs(bb - p.num("leader.arm.bandwidth_hz")) < 1e-9
                            ? 1
                            : 0);
  return m;
}

// ------------------------------------------------------------ registry

const std::vector<ExperimentInfo> &experiments() {
  static const std::vector<ExperimentInfo> list = {
      {"leader-bode", "Fig. 9-10", "clamped leader, 1 N z reference injected on the follower side, swept", run_leader_bode},
      {"follower-bode", "Fig. 12", "free-space follower, 10 mm z sine relayed from the leader side, swept",
       run_follower_bode},
      {"collision", "Fig. 13-14", "follower descends onto a plate 192 mm below X0, target 200 mm", run_collision},
      {"bilateral", "Fig. 15-16", "hand drives leader: 3 N contact, drag, lift, three times", run_bilateral},
      {"calibrate-leader", "Fig. 9", "fits the Lite6 servo delay/bandwidth to the B_z=60 notch-off peak (grid)",
       run_calibrate_leader},
  };
  return list;
}

const ExperimentInfo *find_experiment(const std::string &name) {
  for (const auto &x : experiments())
    if (name == x.name) return &x;
  return nullptr;
}

}  // namespace d6sim
