#include "world/gripper.hpp"

#include <algorithm>
#include <cmath>

namespace d6sim {

HandleModel::HandleModel(const HandleParams &p) : p_(p), x_(p.finger_target_m), target_(p.finger_target_m) {}

bool HandleModel::command_force(double force_n) {
  if (!std::isfinite(force_n)) return false;
  f_ = std::clamp(force_n, -p_.max_force_n, p_.max_force_n);
  return true;
}

void HandleModel::set_finger_target(double opening_m) {
  if (std::isfinite(opening_m)) target_ = std::clamp(opening_m, p_.range_min_m, p_.range_max_m);
}

void HandleModel::step(double dt_s) {
  const double a = (p_.finger_k_npm * (target_ - x_) - p_.finger_b_nspm * v_ + f_) / p_.mass_kg;
  v_ += a * dt_s;  // semi-implicit Euler
  x_ += v_ * dt_s;
  if (x_ < p_.range_min_m || x_ > p_.range_max_m) {  // end stops
    x_ = std::clamp(x_, p_.range_min_m, p_.range_max_m);
    v_ = 0.0;
  }
}

ParallelGripper::ParallelGripper(const GripperParams &p)
    : p_(p), servo_(p.range_max_m), x_(p.range_max_m), target_(p.range_max_m), limit_(p.default_force_limit_n) {}

bool ParallelGripper::command_position(double opening_m, double force_limit_n) {
  if (!std::isfinite(opening_m) || !std::isfinite(force_limit_n) || force_limit_n < 0) return false;
  if (opening_m < p_.range_min_m || opening_m > p_.range_max_m) return false;
  target_ = opening_m;
  limit_ = force_limit_n > 0 ? force_limit_n : p_.default_force_limit_n;
  return true;
}

void ParallelGripper::step(double dt_s) {
  const double dmax = p_.speed_mps * dt_s;
  servo_ += std::clamp(target_ - servo_, -dmax, dmax);
  x_ = servo_;
  f_ = 0.0;
  if (p_.object_width_m > 0 && x_ < p_.object_width_m) {
    // The fingers squeeze the object until the force limit stops them.
    const double x_min = p_.object_width_m - limit_ / p_.object_stiffness_npm;
    x_ = std::max(x_, x_min);
    servo_ = std::max(servo_, x_min);
    f_ = p_.object_stiffness_npm * (p_.object_width_m - x_);
  }
}

}  // namespace d6sim
