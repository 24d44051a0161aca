/// @file experiment_common.cpp
/// The experiments' shared pieces (experiment_common.hpp).
#include "d6sim/experiment_common.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <utility>
#include <sstream>

namespace d6sim::detail {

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

}  // namespace d6sim::detail
