#pragma once
/// @file gripper.hpp
/// The two ends of the gripper channel as 1-DOF models (positions are the
/// opening, m):
/// - HandleModel (leader): the operator's handle, a small mass between the
///   operator's fingers (a spring–damper towards the fingers' target opening)
///   and a servo that renders a force reference ς̂ pushing the handle open, so
///   the operator feels the follower's grip. Reports the opening δ.
/// - ParallelGripper (follower): a position-servoed parallel gripper (speed
///   limited) that closes on an object of given width and stiffness; the
///   squeeze is bounded by the force limit. Reports the grip force ς.
/// Non-finite or out-of-range commands are refused (the previous one stays).

namespace d6sim {

struct HandleParams {
  double range_min_m = 0.0, range_max_m = 0.08;
  double mass_kg = 0.05;
  double finger_k_npm = 200.0;     ///< operator finger stiffness
  double finger_b_nspm = 5.0;      ///< operator finger damping
  double finger_target_m = 0.04;   ///< where the operator's fingers hold the handle
  double max_force_n = 20.0;       ///< the handle servo's force limit
};

class HandleModel {
 public:
  explicit HandleModel(const HandleParams &p);
  /// Force reference ς̂ (N, ≥ 0: opens); clamped to max_force_n. False if refused (non-finite).
  bool command_force(double force_n);
  /// Moves the operator's finger target (clamped to the range).
  void set_finger_target(double opening_m);
  void step(double dt_s);
  double position_m() const { return x_; }
  double velocity_mps() const { return v_; }
  double force_n() const { return f_; }  ///< the force the servo renders

 private:
  HandleParams p_;
  double x_, v_ = 0.0, f_ = 0.0, target_;
};

struct GripperParams {
  double range_min_m = 0.0, range_max_m = 0.08;
  double speed_mps = 0.1;              ///< finger speed limit
  double object_width_m = 0.03;        ///< the object between the fingers (0: none)
  double object_stiffness_npm = 2000;  ///< its stiffness when squeezed
  double default_force_limit_n = 20.0; ///< used when a command gives no limit (0)
};

class ParallelGripper {
 public:
  /// Starts fully open.
  explicit ParallelGripper(const GripperParams &p);
  /// Position reference δ̂ (m, inside the range) and squeeze limit (N, 0 = default). False if refused.
  bool command_position(double opening_m, double force_limit_n);
  void step(double dt_s);
  double position_m() const { return x_; }
  double force_n() const { return f_; }  ///< the grip force ς on the object

 private:
  GripperParams p_;
  double servo_, x_, target_, limit_, f_ = 0.0;
};

}  // namespace d6sim
