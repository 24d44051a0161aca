/// @file exp_calibrate_leader.cpp
/// The experiment calibrate-leader (Fig. 9): fits the Lite6 servo delay/bandwidth to the notch-off peak.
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

}  // namespace d6sim
