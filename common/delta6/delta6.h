#ifndef DELTA6_H
#define DELTA6_H
/// @file delta6.h
/// The Delta6 compliant sensor's kinematic and wrench model, double precision,
/// portable C99: pure functions, no heap, no globals, no I/O. It reproduces
/// the public Delta6 Python SDK (delta6_kinematics/delta6_analytics.py) to
/// 1e-9 on any valid joint angles. The sensor, its geometry, the model and
/// the deliberate deviations from the SDK: common/delta6/README.md.
///
/// Units: joint angles θ in rad (the SDK's joint angles: encoder differences
/// from the neutral pose, direction signs applied); pose [x y z roll pitch yaw]
/// in m and rad (intrinsic XYZ, as se3.h) of the TCP in the sensor base frame;
/// wrench [Fx Fy Fz Mx My Mz] in N and N·m, expressed in the TCP frame. It is
/// the external wrench on the TCP that holds the springs at that deflection.

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Number of joints (3 crank joints for translation, roll, pitch, yaw shafts).
#define D6_JOINTS 6
/// Encoder counts per turn as the SDK converts them (16383, not 16384).
#define D6_COUNTS_PER_TURN_SDK 16383.0
/// Default mechanism range of every joint: |θ_i| ≤ 0.6 rad (≈ 34.4°, ≈ 1564
/// counts). At the box's faces the published ranges are reached: moments
/// k_s·0.6 = 0.384 N·m, forces ≈ ±15 N in x and y (≈ +25/−30 N along z),
/// TCP travel ≈ ±40 mm (x, y) and ±30 mm (z). FK, IK, the Jacobians and the
/// wrench map are regular (no singularity, no branch switch) in the whole box
/// (README.md, "Joint range").
#define D6_THETA_LIMIT_RAD 0.6
/// d6_inverse_wrench accepts solutions this far outside the joint range (its
/// solutions are accurate to ~1e-11 rad; a wrench made at the boundary stays valid).
#define D6_RANGE_SLACK_RAD 1e-9

typedef enum {
  D6_VARIANT_ORIGINAL = 0,                 ///< k_s on every joint
  D6_VARIANT_DOUBLE_SPRINGS_ROLL_PITCH = 1 ///< 2·k_s on joints 4 and 5
} d6_variant_t;

typedef enum {
  D6_OK = 0,
  D6_ERR_NONFINITE = 1,     ///< NaN or ±inf input (or input so large the result overflows)
  D6_ERR_UNREACHABLE = 2,   ///< no kinematic solution (FK discriminant < 0, IK leg unreachable)
  D6_ERR_OUT_OF_RANGE = 3,  ///< outside the mechanism's joint range (params.theta_*_rad)
  D6_ERR_NOT_CONVERGED = 4, ///< Newton solver hit its iteration bound
  D6_ERR_SINGULAR = 5,      ///< singular Jacobian
  D6_ERR_PARAM = 6          ///< invalid parameter struct or argument
} d6_status_t;

/// Geometry, springs and ranges. Lengths in mm as the SDK's geometry.
typedef struct {
  double rf_mm;              ///< crank (short arm) length, 40.0
  double re_mm;              ///< parallel rod length, 120.0
  double f_mm;               ///< base radius, 72.0
  double e_mm;               ///< platform radius, 21.24
  double theta_offset_rad;   ///< added to θ1..θ3, π/6
  double z_offset_mm;        ///< upper + lower mounting offsets, 33 + 30
  double k_s_nm_per_rad;     ///< spring stiffness per joint, 0.639236
  d6_variant_t variant;      ///< spring variant
  int8_t joint_sign[D6_JOINTS];          ///< encoder direction signs, [+1 +1 +1 −1 −1 −1]
  double theta_min_rad[D6_JOINTS];       ///< mechanism range, lower bound per joint
  double theta_max_rad[D6_JOINTS];       ///< mechanism range, upper bound per joint
} d6_params_t;

/// The published defaults (delta6-model.md), variant ORIGINAL.
void d6_params_default(d6_params_t *p);
/// Parses "original" / "double-springs-roll-pitch". Returns D6_ERR_PARAM otherwise.
d6_status_t d6_variant_from_name(const char *name, d6_variant_t *out);
const char *d6_variant_name(d6_variant_t v);
const char *d6_status_str(d6_status_t s);
/// D6_OK if every field is finite and physically meaningful.
d6_status_t d6_params_validate(const d6_params_t *p);
/// Spring stiffness of joint i (0..5) in N·m/rad, variant applied.
double d6_joint_stiffness(const d6_params_t *p, int i);

/// SDK joint angles from signed encoder count differences (count − zero offset):
/// θ_i = sign_i · counts_i / 16383 · 2π.
void d6_theta_from_counts(const d6_params_t *p, const int32_t counts[D6_JOINTS],
                          double theta_rad[D6_JOINTS]);

/// D6_OK if θ is finite and inside [theta_min_rad, theta_max_rad].
d6_status_t d6_check_range(const d6_params_t *p, const double theta_rad[D6_JOINTS]);

/// Forward kinematics (closed form): θ → TCP pose. Does not apply the range
/// check (the SDK does not); D6_ERR_UNREACHABLE when the spheres don't meet.
d6_status_t d6_fk(const d6_params_t *p, const double theta_rad[D6_JOINTS], double pose[6]);
/// The neutral pose: the TCP pose at θ = 0 (where the zero offsets are
/// taken; the rest pose of an unloaded sensor), i.e. d6_fk at zero angles.
/// D6_ERR_PARAM for invalid parameters or a NULL pose, D6_ERR_UNREACHABLE
/// when the geometry has no neutral pose; pose is untouched then.
d6_status_t d6_neutral_pose(const d6_params_t *p, double pose[6]);
/// Inverse kinematics (closed form): TCP pose → θ. D6_ERR_UNREACHABLE when a
/// leg cannot reach the target.
d6_status_t d6_ik(const d6_params_t *p, const double pose[6], double theta_rad[D6_JOINTS]);
/// Jacobian J[i][j] = ∂pose_i/∂θ_j at θ (analytic). Block diagonal: the
/// position depends on θ1..θ3 only, roll/pitch/yaw on θ4..θ6 only.
/// D6_ERR_SINGULAR at a kinematic or gimbal singularity.
d6_status_t d6_jacobian(const d6_params_t *p, const double theta_rad[D6_JOINTS], double J[6][6]);
/// IK Jacobian Jik[i][j] = ∂θ_i/∂pose_j at the pose FK(θ) (the inverse of
/// d6_jacobian's blocks). The force part of the wrench map is Jikᵀ·τ (virtual work).
d6_status_t d6_ik_jacobian(const d6_params_t *p, const double theta_rad[D6_JOINTS],
                           double Jik[6][6]);

/// Forward wrench map M(τ) from spring torques τ (N·m): the SDK's
/// calculate_end_force. Orientation from FK at θ_i = τ_i / k_i.
d6_status_t d6_wrench_from_torque(const d6_params_t *p, const double tau_nm[D6_JOINTS],
                                  double wrench_tcp[6]);
/// Forward wrench from joint angles: τ_i = k_i·θ_i, then M(τ). The SDK's
/// update(θ) + get_end_force(). Optionally returns the pose (may be NULL).
d6_status_t d6_wrench(const d6_params_t *p, const double theta_rad[D6_JOINTS],
                      double wrench_tcp[6], double pose_or_null[6]);
/// ∂wrench/∂θ (analytic), for the Newton solver.
d6_status_t d6_wrench_jacobian(const d6_params_t *p, const double theta_rad[D6_JOINTS],
                               double Jw[6][6]);

/// Newton solver settings and report.
typedef struct {
  int max_iterations;      ///< bound on Newton steps (default 20)
  double tol_force_n;      ///< residual tolerance on forces (default 1e-9 N)
  double tol_moment_nm;    ///< residual tolerance on moments (default 1e-11 N·m)
} d6_solver_opts_t;
typedef struct {
  int iterations;          ///< Newton steps taken
  double residual_norm;    ///< ‖M(τ*) − W‖ (∞-norm, mixed units) at exit
} d6_solver_info_t;
void d6_solver_opts_default(d6_solver_opts_t *o);

/// Inverse wrench map: desired TCP wrench W → joint angles θ* with
/// d6_wrench(θ*) = W, and the pose FK(θ*). Newton with the analytic Jacobian,
/// warm-started from theta_guess (NULL: cold start from zero), bounded by
/// opts->max_iterations (opts NULL: defaults). Status D6_OK (converged),
/// D6_ERR_NOT_CONVERGED, D6_ERR_OUT_OF_RANGE (solution outside the joint
/// range), D6_ERR_NONFINITE. info and pose_or_null may be NULL.
/// A guess where the model is undefined falls back to the cold start. Each
/// step is the full Newton step unless it leaves the model's domain or does
/// not lower the residual (then halved, at most 12 times), and no step moves
/// a joint by more than 0.25 rad. Once within tolerance, one more Newton step
/// is kept if it lowers the residual, so θ* is exact to rounding (that step is
/// not counted in info->iterations). A solution up to D6_RANGE_SLACK_RAD
/// outside the joint range counts as in range. On D6_OK, D6_ERR_OUT_OF_RANGE,
/// D6_ERR_NOT_CONVERGED and D6_ERR_SINGULAR, theta_rad and the pose hold the
/// last iterate (usable as the next warm start); on D6_ERR_PARAM and
/// D6_ERR_NONFINITE the outputs are untouched.
d6_status_t d6_inverse_wrench(const d6_params_t *p, const double wrench_tcp[6],
                              const double theta_guess_or_null[D6_JOINTS],
                              const d6_solver_opts_t *opts_or_null,
                              double theta_rad[D6_JOINTS], double pose_or_null[6],
                              d6_solver_info_t *info_or_null);

#ifdef __cplusplus
}
#endif
#endif /* DELTA6_H */
