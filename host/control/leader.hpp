#pragma once
/// @file leader.hpp
/// The leader-side Delta6 admittance controller (paper Sec. IV-B, Fig. 5),
/// one step per f^L_admt tick:
///
///   1. haptic reference ᵀW^L_d (from the follower, see coupling.hpp) → zeroed
///      if the input says it is stale (watchdog fallback) → 6-D notch → W̆_d;
///   2. admittance (eq. 2): B^L·Ẋ_d = ᵀW^L_hand − W̆_d → desired TCP state χ^L_d;
///   3. inverse force mapping: W̆_d → θ* → target Delta6 state ᴹχ̂^L_T;
///   4. flange command ᴳχ̂^L_M = χ^L_d ⊖ ᴹχ̂^L_T.
///
/// Lifecycle: configure(params) → activate(flange, delta6) captures
/// X^L_0 = ᴳχ_M ⊕ ᴹχ_T and resets notch, admittance and warm start →
/// step(input, dt) → deactivate() returns the hold command.
/// Faults (non-finite / out-of-range input, bad dt, numerical failure) latch:
/// the controller returns its last safe command (zero twist) with the fault
/// set, until activate() is called again.

#include "control/admittance.hpp"
#include "control/inverse_force_map.hpp"
#include "control/notch.hpp"
#include "control/types.hpp"

namespace d6 {
namespace control {

/// All leader parameters. Defaults: paper Table II where it gives a value.
struct LeaderParams {
  AdmittanceParams admittance{};   ///< B^L = [60 60 100 0.3 0.3 0.2], max_twist
  NotchParams notch{};             ///< f_s = 150 Hz, f0 = 1 Hz, κ = 1.2, λ = 0.27
  InverseForceMapParams render{};  ///< Delta6 model, solver, max_render_wrench
  /// Inputs beyond this per-axis magnitude are treated as sensor/link faults:
  /// N (x y z), N·m (roll pitch yaw). Well beyond Delta6's ±15 N / ±0.4 N·m.
  Vec6 max_input_wrench = vec6(60.0, 60.0, 60.0, 2.0, 2.0, 2.0);
  double dt_max_s = 0.1;  ///< largest accepted step, s (> 0)

  /// Ok, or the first offending field, prefixed: "admittance.damping[2]",
  /// "notch.lambda[0]", "render.max_render_wrench[3]", "max_input_wrench[1]", "dt_max_s".
  ParamError validate() const;
};

/// Inputs of one leader step.
struct LeaderInput {
  /// ᵀW^L: the leader Delta6's measured wrench (= the operator's hand wrench), TCP frame.
  Vec6 wrench_hand = Vec6::Zero();
  /// ᵀW^L_d: the haptic reference from the follower (coupling.hpp:
  /// haptic_reference()), TCP frame, the latest sample held.
  Vec6 wrench_reference = Vec6::Zero();
  /// False when the watchdog says the reference is stale: the leader then
  /// renders zero (safe fallback) and reports reference_zeroed.
  bool reference_fresh = true;
};

/// Output of one leader step.
struct LeaderCommand {
  FrameState flange;       ///< ᴳχ̂^L_M: next-tick flange target (pose, twist; accel 0)
  FrameState tcp_desired;  ///< χ^L_d: admittance-consistent desired TCP state in G
  Vec6 delta6_target = Vec6::Zero();  ///< ᴹX̂^L_T: target Delta6 pose (TCP in flange frame)
  std::array<double, 6> delta6_theta_rad{};  ///< θ* of the target
  Vec6 reference_filtered = Vec6::Zero();    ///< W̆_d after fallback and notch
  Vec6 wrench_rendered = Vec6::Zero();       ///< what the target deflection renders
  bool reference_zeroed = false;             ///< fallback active this step (stale reference)
  bool render_saturated = false;             ///< max_render_wrench clipped the reference
  bool render_held = false;                  ///< inverse mapping failed; previous target kept
  bool twist_clamped = false;                ///< admittance max_twist limited an axis
  Fault fault = Fault::None;                 ///< latched fault; command is the held safe one
  bool ok() const { return fault == Fault::None; }
};

class LeaderController {
 public:
  /// Validates and stores the parameters (Unconfigured/Inactive → Inactive).
  /// Refused while Active (returns "lifecycle"). On error the state is unchanged.
  ParamError configure(const LeaderParams &p);
  /// Captures X^L_0 = flange ⊕ delta6 (measured states), resets the notch, the
  /// admittance (X_d = X_0) and the warm start, clears faults (Inactive → Active).
  /// The initial command renders zero wrench: flange = X_0 ⊖ FK(0).
  /// Returns false (and stays Inactive) if not configured or the states are not finite.
  bool activate(const FrameState &flange_measured, const FrameState &delta6_measured);
  /// One control step over dt (s). Never throws, never allocates.
  const LeaderCommand &step(const LeaderInput &in, double dt_s);
  /// Active → Inactive. Returns the safe command: the last commanded flange
  /// pose with zero twist and acceleration.
  const LeaderCommand &deactivate();

  Lifecycle state() const { return state_; }
  Fault fault() const { return last_.fault; }
  /// X^L_0 captured at activation (TCP pose in G).
  const Vec6 &tcp_pose_0() const { return tcp_pose_0_; }
  const LeaderParams &params() const { return params_; }
  const LeaderCommand &last() const { return last_; }

 private:
  void hold_with(Fault f);

  LeaderParams params_{};
  Lifecycle state_ = Lifecycle::Unconfigured;
  Notch6 notch_{};
  Admittance admittance_{};
  InverseForceMap render_{};
  Vec6 tcp_pose_0_ = Vec6::Zero();
  LeaderCommand last_{};
};

}  // namespace control
}  // namespace d6
