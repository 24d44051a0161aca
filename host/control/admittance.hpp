#pragma once
/// @file admittance.hpp
/// Damping-only Cartesian admittance of the leader (paper eq. 2):
///
///   B^L · ᵀẊ^L_d = ᵀW^L_hand − ᵀW̆^L_d
///
/// The wrench error (TCP frame) gives the commanded TCP twist
/// ᵀẊ_d = [v; ω] = B⁻¹·e_W (per axis, optionally clamped to max_twist). Per
/// step the increment ΔX = [v·dt; Δφ] is built with forward Euler in
/// translation and through the XYZ Euler-rate Jacobian in orientation: the
/// increment's angles Δφ integrate φ̇ = J_XYZ(φ)⁻¹·ω from φ = 0 over dt (RK4,
/// ω constant over the step; to first order Δφ = ω·dt since J_XYZ(0) = I), and
/// the increment is applied in the TCP frame with ⊕:  X_d ← X_d ⊕ ΔX. A
/// constant moment therefore gives exactly R_d(t) = R_d(0)·exp([B⁻¹M]× t).
/// The desired TCP state carries the twist in the global frame G.

#include "control/types.hpp"

namespace d6 {
namespace control {

/// Parameters of the admittance. Defaults: paper Table II.
struct AdmittanceParams {
  /// B^L per axis: N·s/m (x y z), N·m·s/rad (roll pitch yaw), > 0.
  Vec6 damping = vec6(60.0, 60.0, 100.0, 0.3, 0.3, 0.2);
  /// Per-axis clamp on the commanded TCP twist: m/s, rad/s, > 0.
  Vec6 max_twist = vec6(0.5, 0.5, 0.5, 2.0, 2.0, 2.0);

  /// Ok, or "damping[i]" / "max_twist[i]".
  ParamError validate() const;
};

/// The admittance integrator. Pure: state in the object, no I/O.
class Admittance {
 public:
  ParamError configure(const AdmittanceParams &p);
  /// Starts at the TCP pose X_0 (in G) with zero twist.
  void reset(const Vec6 &tcp_pose_0);
  /// One step with wrench error e_W = W_hand − W̆_d (TCP frame) over dt (s).
  /// Returns the new desired TCP state χ^L_d (pose in G, twist in G).
  /// `twist_clamped` (may be null) is set when max_twist limited an axis.
  const FrameState &step(const Vec6 &wrench_error, double dt_s, bool *twist_clamped = nullptr);

  /// The body-frame twist B⁻¹·e_W (clamped) of the last step, TCP frame.
  const Vec6 &twist_tcp() const { return twist_tcp_; }
  const FrameState &desired() const { return desired_; }
  const AdmittanceParams &params() const { return params_; }

 private:
  AdmittanceParams params_{};
  FrameState desired_{};
  Vec6 twist_tcp_ = Vec6::Zero();
};

}  // namespace control
}  // namespace d6
