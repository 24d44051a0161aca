#pragma once
/// @file inverse_force_map.hpp
/// Delta6 inverse force mapping (paper Sec. IV-B): the Delta6 acts as a 6-DOF
/// series-elastic actuator, so a desired TCP wrench W̆ is rendered by deflecting
/// it: solve M(τ*) = W̆ (d6_inverse_wrench, Newton, warm-started from the
/// previous tick's solution), θ* = τ*/k_s, and the target Delta6 state
/// ᴹχ̂_T = (FK(θ*), 0, 0): the TCP pose in the flange frame M that, once the arm
/// puts its flange there, makes the springs push on the hand with W̆.
///
/// Before solving, W̆ is saturated per axis to `max_render_wrench` (inside the
/// mechanism's range). If the solver still fails (not converged / outside the
/// joint range) the previous solution is kept ("held") and reported: the
/// rendered force then stays at its last good value instead of jumping.

#include <array>

#include "control/types.hpp"
#include "delta6/delta6.h"

namespace d6 {
namespace control {

/// Parameters of the inverse mapping.
struct InverseForceMapParams {
  d6_params_t delta6;       ///< sensor model; d6_params_default() (k_s = 0.639236 N·m/rad)
  d6_solver_opts_t solver;  ///< Newton bounds; d6_solver_opts_default()
  /// Per-axis saturation of the wrench to render: N (x y z), N·m (roll pitch yaw), > 0.
  Vec6 max_render_wrench = vec6(10.0, 10.0, 10.0, 0.25, 0.25, 0.25);

  InverseForceMapParams();  ///< fills delta6 and solver with their C defaults
  /// Ok, or "delta6" (d6_params_validate failed), "solver.max_iterations",
  /// "solver.tol_force_n", "solver.tol_moment_nm", "max_render_wrench[i]".
  ParamError validate() const;
};

/// Result of one mapping.
struct RenderTarget {
  std::array<double, 6> theta_rad{};    ///< θ* (SDK joint angles), rad
  Vec6 delta6_pose = Vec6::Zero();      ///< FK(θ*): target TCP pose in the flange frame
  Vec6 wrench_rendered = Vec6::Zero();  ///< the wrench actually rendered (after saturation / hold)
  d6_status_t status = D6_OK;           ///< solver status of this call
  int iterations = 0;                   ///< Newton steps taken this call
  bool saturated = false;               ///< max_render_wrench clipped an axis
  bool held = false;                    ///< solver failed; previous solution kept
};

/// Warm-started inverse force mapping. Pure: state (last solution) in the object.
class InverseForceMap {
 public:
  ParamError configure(const InverseForceMapParams &p);
  /// Forgets the warm start; the held solution becomes θ = 0 (neutral pose, zero wrench).
  void reset();
  /// Maps a finite wrench (TCP frame) to the target Delta6 state.
  const RenderTarget &solve(const Vec6 &wrench_tcp);

  const RenderTarget &last() const { return last_; }
  /// The neutral Delta6 pose FK(0) (configured model).
  const Vec6 &neutral_pose() const { return neutral_pose_; }
  const InverseForceMapParams &params() const { return params_; }

 private:
  InverseForceMapParams params_{};
  RenderTarget last_{};
  Vec6 neutral_pose_ = Vec6::Zero();
};

}  // namespace control
}  // namespace d6
