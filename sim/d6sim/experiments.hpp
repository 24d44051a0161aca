#pragma once
/// @file experiments.hpp
/// The paper's experiments (Sec. V) as functions of the parameter set. Each
/// writes metrics.json, CSV traces and PNG plots into the output directory
/// and returns its metrics.
#include <csignal>
#include <string>
#include <vector>

#include "d6sim/config.hpp"
#include "d6sim/analysis.hpp"
#include "d6sim/output.hpp"
#include "world/hand.hpp"

namespace d6sim {

struct RunOptions {
  std::string out_dir;
  std::string net = "local";
  uint64_t seed = 1;
  bool plots = true;
  /// Raised (non-zero) by a signal handler: the running session throws Interrupted.
  const volatile std::sig_atomic_t *stop = nullptr;
};

struct ExperimentInfo {
  const char *name;
  const char *figure;
  const char *summary;
  Metrics (*run)(const Params &, const RunOptions &);
};

const std::vector<ExperimentInfo> &experiments();
const ExperimentInfo *find_experiment(const std::string &name);

Metrics run_leader_bode(const Params &p, const RunOptions &o);
Metrics run_follower_bode(const Params &p, const RunOptions &o);
Metrics run_collision(const Params &p, const RunOptions &o);
Metrics run_bilateral(const Params &p, const RunOptions &o);
Metrics run_calibrate_leader(const Params &p, const RunOptions &o);

/// The bilateral experiment's operator hand (params bilateral.*, hand.k_npm,
/// follower.K): from the leader TCP's start pose x0, rest 0.5 s, then per
/// repeat down to the depth where the hand's stiffness in series with K^F_z
/// gives press_force_n on the plate, hold, drag along x, lift, come back.
/// Used by `d6sim experiment bilateral` and by the leader's `d6sim world`.
struct BilateralHand {
  Trajectory trajectory;                  ///< hand pose vs time from the hand's start (s)
  std::vector<TimeWindow> drag_windows_s; ///< where each drag's force oscillation is measured
  double depth_m;                         ///< hand target depth below x0
};
/// Throws ConfigError naming the key (bilateral.repeats in 1..20, hand.*).
BilateralHand bilateral_hand(const Params &p, const Vec6 &x0);

}  // namespace d6sim
