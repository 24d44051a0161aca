#include "d6sim/experiments.hpp"

namespace d6sim {

// The experiments are one file each (exp_*.cpp); their shared pieces are in
// experiment_common.cpp.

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
