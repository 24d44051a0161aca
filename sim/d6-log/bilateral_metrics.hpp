#pragma once
/// @file bilateral_metrics.hpp
/// The bilateral metrics of a recorded multi-process run, with the keys and
/// the definitions of `d6sim experiment bilateral` (d6sim::BilateralScore):
/// from each side's SIM_TRUTH (the hand's power into the leader TCP, the
/// plate's into the follower TCP, the plate's normal force) and each side's
/// DELTA6_SAMPLE (F^F_ext,z and W^L_z as the sensors measured them, through
/// the real firmware → CAN → delta6d path). Time is the hand's trajectory
/// time (sim_truth_t.hand_time_s), so the drag windows are those of the
/// in-process run; nothing before the hand starts is counted.
#include <string>

#include "d6sim/config.hpp"
#include "d6sim/output.hpp"

namespace d6log {

struct BilateralLogOptions {
  std::string leader_prefix = "L.";
  std::string follower_prefix = "F.";
};

/// Reads the log up to its end (or its cut) and returns the metrics plus the
/// message counts it used. Throws LogError (unreadable) or d6sim::ConfigError
/// (params), and LogError when the log has no leader or follower SIM_TRUTH.
d6sim::Metrics bilateral_metrics_from_log(const std::string &path, const d6sim::Params &p,
                                          const BilateralLogOptions &o);

}  // namespace d6log
