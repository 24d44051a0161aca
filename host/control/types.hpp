#pragma once
/// @file types.hpp
/// Shared vocabulary of the control library: 6-vectors, frame states χ,
/// fault codes, parameter errors, the controller lifecycle, and the χ-level
/// ⊕ / ⊖ operators of common/se3 (se3.h). The pose-only helpers and the
/// vector types come from host/geometry (geometry/pose.hpp), re-exported here.
///
/// Conventions (README.md at the top, "Architecture"; paper Sec. IV):
/// - pose X = [x y z φ ϑ ψ] (m, rad), intrinsic XYZ Euler angles;
/// - wrench W = [Fx Fy Fz Mx My Mz] (N, N·m), expressed in the TCP frame {T}
///   unless a name says otherwise; the Delta6 reports the *external* wrench
///   acting on its TCP (delta6.h);
/// - a frame state χ = (pose, twist, accel) of a frame relative to its parent,
///   twist and accel expressed in the parent (se3.h);
/// - time steps dt in seconds, passed in by the caller; nothing here reads a
///   clock or does I/O.

#include <Eigen/Core>
#include <cstdint>
#include <cmath>
#include <string>
#include <utility>

#include "geometry/pose.hpp"
#include "se3/se3.h"

namespace d6 {
namespace control {

/// A 6-vector: pose, twist, wrench or per-axis parameter ([lin ×3, ang ×3]).
using geometry::Vec6;
using geometry::Vec3;
/// Builds a Vec6 from six numbers (handy for parameter defaults).
using geometry::vec6;
/// Pose-only ⊕ vec(T(a)·T(b)), ⊖ vec(T(a)·T(b)⁻¹), and b seen from a vec(T(a)⁻¹·T(b)).
using geometry::pose_between;
using geometry::pose_compose;
using geometry::pose_difference;
/// True if all six values are finite.
using geometry::all_finite;

/// Frame state χ = (X, Ẋ, Ẍ) of a frame B in its parent A; see se3.h.
/// twist = [v; ω] and accel = [a; α] are expressed in A.
struct FrameState {
  Vec6 pose = Vec6::Zero();   ///< [x y z φ ϑ ψ], m and rad
  Vec6 twist = Vec6::Zero();  ///< [v ω], m/s and rad/s, in the parent frame
  Vec6 accel = Vec6::Zero();  ///< [a α], m/s² and rad/s², in the parent frame

  /// A state at `pose` with zero twist and acceleration.
  static FrameState at(const Vec6 &pose);
  /// Keeps the pose, zeroes twist and acceleration (a safe, at-rest command).
  void stop();
  /// True if every component is finite.
  bool finite() const;
};

/// Conversions to and from the C struct of se3.h.
se3_state_t to_se3(const FrameState &s);
FrameState from_se3(const se3_state_t &s);

/// χ_a ⊕ χ_b (a: A in G, b: B in A → B in G), se3_compose.
FrameState compose(const FrameState &a, const FrameState &b);
/// χ_a ⊖ χ_b (a: B in G, b: B in C → C in G), se3_difference.
FrameState difference(const FrameState &a, const FrameState &b);

/// Why a step did not run normally. A controller that faults holds its last
/// safe command (see each controller) until it is re-activated.
enum class Fault : std::uint8_t {
  None = 0,
  NotActive,        ///< step() called before configure()+activate() or after deactivate()
  NonFiniteInput,   ///< NaN or ±inf in an input
  InputOutOfRange,  ///< an input beyond its configured physical limit
  BadTimeStep,      ///< dt not in (0, dt_max_s]
  NumericalFailure  ///< internal computation produced a non-finite value
};
/// Short name of a fault ("none", "not-active", "non-finite-input", ...).
const char *fault_name(Fault f);

/// Result of configure(): ok, or the name of the first offending parameter
/// (e.g. "damping[2]", "notch.lambda[0]") and why it was rejected.
struct ParamError {
  std::string parameter;  ///< empty when ok
  std::string reason;     ///< human-readable reason, empty when ok
  bool ok() const { return parameter.empty(); }
  /// "parameter: reason", or "ok".
  std::string message() const;
  static ParamError none() { return {}; }
  static ParamError bad(std::string param, std::string why) {
    return {std::move(param), std::move(why)};
  }
};

/// Controller lifecycle, as in cartesian_controllers / ROS 2 lifecycle nodes:
/// configure (validate) → activate (capture X_0, reset state) → step … →
/// deactivate (safe command) → activate again, or configure anew.
enum class Lifecycle : std::uint8_t {
  Unconfigured = 0,  ///< no valid parameters yet
  Inactive,          ///< configured, not running
  Active             ///< running; step() produces commands
};
const char *lifecycle_name(Lifecycle s);

namespace detail {
/// configure() is refused while Active (deactivate() first); ok otherwise.
ParamError check_configurable(Lifecycle s);
/// Parameter checks used by every configure(); each returns a ParamError naming
/// `name[i]` on failure.
ParamError check_positive(const std::string &name, const Vec6 &v);
ParamError check_nonnegative(const std::string &name, const Vec6 &v);
ParamError check_positive(const std::string &name, double v);
ParamError check_nonnegative(const std::string &name, double v);
ParamError check_range(const std::string &name, const Vec6 &v, double lo, double hi);

/// The checks at the top of every controller's step(): not active → fault
/// NotActive; a latched fault → keep holding; a bad dt → hold_with(BadTimeStep).
/// Returns true when step() must return its last command unchanged.
template <class Command, class Hold>
bool step_refused(Lifecycle s, Command &last, double dt_s, double dt_max_s, Hold hold_with) {
  if (s != Lifecycle::Active) {
    last.fault = Fault::NotActive;
    return true;
  }
  if (last.fault != Fault::None) return true;  // latched: keep holding
  if (!std::isfinite(dt_s) || !(dt_s > 0.0) || dt_s > dt_max_s) {
    hold_with(Fault::BadTimeStep);
    return true;
  }
  return false;
}
}  // namespace detail

}  // namespace control
}  // namespace d6
