#pragma once
/// @file experiment_common.hpp
/// What the experiments (one file each: exp_*.cpp) share: the metrics every
/// run reports, output paths, the session set-up, and the sinusoidal sweep
/// with its Bode metrics and plots. Internal to d6sim_core.
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "d6sim/analysis.hpp"
#include "d6sim/config.hpp"
#include "d6sim/experiments.hpp"
#include "d6sim/output.hpp"
#include "d6sim/session.hpp"

namespace d6sim::detail {

/// experiment, net, seed and overrides: the metrics every run starts with.
void common_metrics(Metrics &m, const std::string &name, const Params &p, const RunOptions &o);

/// o.out_dir/f.
std::string path(const RunOptions &o, const std::string &f);

/// Measurement window for frequency f: a whole number of periods, at least
/// `cycles` and at least min_s long.
double window_s(double f, double cycles, double min_s);

/// Peak of a sampled Bode gain curve, refined by a parabola through the
/// maximum and its neighbours in log f.
void bode_peak(const std::vector<BodePoint> &b, double &g_pk, double &f_pk);

/// freq_hz, gain_db and phase_deg arrays.
void bode_metrics(Metrics &m, const std::vector<BodePoint> &b);

void write_bode_csv(const std::string &file, const std::vector<BodePoint> &b);

/// The session set-up every experiment shares: network condition, seed and
/// the interrupt flag of the run.
SessionConfig session_config(const RunOptions &o, uint64_t seed);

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
                      uint64_t (Session::*faults)() const);

/// What both Bode experiments report: the arrays, the 1.5 Hz point, the
/// −3 dB bandwidth, the network and fault counts; writes bode.csv.
void bode_sweep_metrics(Metrics &m, const RunOptions &o, const SweepResult &r);

/// bode.png (gain and phase) and time_1p5hz.png (the named columns of
/// time_1p5hz.csv against t).
void sweep_plots(const RunOptions &o, const std::string &bode_title, const std::string &trace_title,
                 const std::string &ylabel, const std::vector<std::pair<int, std::string>> &columns);

}  // namespace d6sim::detail
