#pragma once
/// @file experiments.hpp
/// The paper's experiments (Sec. V) as functions of the parameter set. Each
/// writes metrics.json, CSV traces and PNG plots into the output directory
/// and returns its metrics.
#include <csignal>
#include <string>
#include <vector>

#include "d6sim/config.hpp"
#include "d6sim/output.hpp"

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

}  // namespace d6sim
