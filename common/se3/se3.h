#ifndef SE3_H
#define SE3_H
/// @file se3.h
/// Poses, rigid transforms and the kinematic composition operators ⊕ / ⊖ of
/// the paper (Sec. IV-A), in portable C99: no heap, no globals, no I/O.
///
/// Conventions (architecture.md):
/// - A pose X = [x, y, z, φ, ϑ, ψ] (m, rad) uses intrinsic XYZ Euler angles:
///   R = Rx(φ)·Ry(ϑ)·Rz(ψ). T(X) = [R p; 0 1]. vec_XYZ(T) returns
///   ϑ ∈ [−π/2, π/2], φ, ψ ∈ (−π, π].
/// - `T_G_M` is the pose of frame M in frame G (maps M coordinates to G).
/// - A frame state χ = (X, twist, accel) describes a frame B relative to its
///   parent A: twist = [v; ω] is the linear velocity of B's origin and the
///   angular velocity of B relative to A, both expressed in A; accel = [a; α]
///   their time derivatives, also in A.
///
/// Euler-rate Jacobian (ω in the parent frame, from XYZ Euler rates):
///   ω = J_XYZ(φ, ϑ) · [φ̇ ϑ̇ ψ̇]ᵀ,
///   J_XYZ = [ 1   0      sϑ    ]
///           [ 0   cφ    −sφ·cϑ ]
///           [ 0   sφ     cφ·cϑ ],   det J_XYZ = cϑ.
///
/// Composition χ_c = χ_a ⊕ χ_b (a: A in G, b: B in A, c: B in G), with
/// r = R_a·p_b, ω_b' = R_a·ω_b, v_b' = R_a·v_b:
///   T_c = T_a·T_b
///   ω_c = ω_a + ω_b'
///   v_c = v_a + ω_a × r + v_b'
///   α_c = α_a + R_a·α_b + ω_a × ω_b'
///   a_c = a_a + α_a × r + ω_a × (ω_a × r) + 2·ω_a × v_b' + R_a·a_b
/// Difference χ_c = χ_a ⊖ χ_b is the unique χ_c with χ_c ⊕ χ_b = χ_a
/// (a: B in G, b: B in C, c: C in G), with R_c = R_a·R_bᵀ, r = R_c·p_b:
///   T_c = T_a·T_b⁻¹
///   ω_c = ω_a − R_c·ω_b
///   v_c = v_a − ω_c × r − R_c·v_b
///   α_c = α_a − R_c·α_b − ω_c × (R_c·ω_b)
///   a_c = a_a − α_c × r − ω_c × (ω_c × r) − 2·ω_c × (R_c·v_b) − R_c·a_b

#ifdef __cplusplus
extern "C" {
#endif

/// Result of the functions that can fail.
typedef enum {
  SE3_OK = 0,
  SE3_ERR_SINGULAR = 1,  ///< |cos ϑ| below the caller's threshold (gimbal lock)
  SE3_ERR_NONFINITE = 2  ///< an input was NaN or ±inf; outputs untouched
} se3_status_t;

/// Default threshold on |cos ϑ| below which the Euler-rate inverse is refused.
#define SE3_GIMBAL_MIN_COS 1e-6

/// Homogeneous transform: rotation R (row-major, R[row][col]) and translation p_m.
typedef struct {
  double R[3][3];
  double p_m[3];  ///< translation, m
} se3_tf_t;

/// Frame state χ = (pose, twist, acceleration); see the file comment.
typedef struct {
  double pose[6];   ///< [x y z φ ϑ ψ], m and rad
  double twist[6];  ///< [vx vy vz ωx ωy ωz], m/s and rad/s, in the parent frame
  double accel[6];  ///< [ax ay az αx αy αz], m/s² and rad/s², in the parent frame
} se3_state_t;

/// The identity transform.
void se3_tf_identity(se3_tf_t *out);
/// T(X): pose → transform.
void se3_tf_from_pose(const double pose[6], se3_tf_t *out);
/// vec_XYZ(T): transform → pose. At the gimbal singularity (|cos ϑ| < 1e-12)
/// ψ is set to 0 and φ absorbs the rotation, so the result still maps back to T.
/// Same branch as scipy's Rotation.as_euler('XYZ'); scipy already locks (ψ = 0)
/// for |ϑ ∓ π/2| ≲ 1e-7, where this keeps the (still valid) φ/ψ split. Outside
/// the lock the angles map back to R to rounding, however close to it. A
/// non-finite entry in R gives NaN angles.
void se3_pose_from_tf(const se3_tf_t *T, double pose[6]);
/// Rotation matrix R = Rx(φ)·Ry(ϑ)·Rz(ψ) from intrinsic XYZ angles.
void se3_rot_from_rpy(const double rpy[3], double R[3][3]);
/// Intrinsic XYZ angles from a rotation matrix (same branch as se3_pose_from_tf).
void se3_rpy_from_rot(const double R[3][3], double rpy[3]);
/// out = a·b (out may alias a or b).
void se3_tf_mul(const se3_tf_t *a, const se3_tf_t *b, se3_tf_t *out);
/// out = a⁻¹ (out may alias a).
void se3_tf_inv(const se3_tf_t *a, se3_tf_t *out);
/// y = T·x for a point x (y may alias x).
void se3_tf_apply(const se3_tf_t *T, const double x[3], double y[3]);

/// J_XYZ(φ, ϑ): ω = J·[φ̇ ϑ̇ ψ̇]ᵀ. Always defined.
void se3_euler_rate_jacobian(const double rpy[3], double J[3][3]);
/// J_XYZ⁻¹: [φ̇ ϑ̇ ψ̇]ᵀ = J⁻¹·ω. Returns SE3_ERR_SINGULAR (Jinv untouched) when
/// |cos ϑ| < min_cos (use SE3_GIMBAL_MIN_COS), SE3_ERR_NONFINITE on NaN/inf.
se3_status_t se3_euler_rate_jacobian_inv(const double rpy[3], double min_cos, double Jinv[3][3]);
/// Euler rates from an angular velocity: rates = J⁻¹(rpy)·ω (same errors; also
/// SE3_ERR_NONFINITE, rates untouched, if a finite ω overflows the result).
se3_status_t se3_euler_rates_from_omega(const double rpy[3], const double omega[3], double min_cos,
                                        double rates[3]);

/// χ_out = χ_a ⊕ χ_b (out may alias a or b). Formulas in the file comment.
void se3_compose(const se3_state_t *a, const se3_state_t *b, se3_state_t *out);
/// χ_out = χ_a ⊖ χ_b, so that χ_out ⊕ χ_b = χ_a (out may alias a or b).
void se3_difference(const se3_state_t *a, const se3_state_t *b, se3_state_t *out);

/// Pose-only shorthands: out = vec(T(a)·T(b)) and out = vec(T(a)·T(b)⁻¹).
void se3_pose_compose(const double a[6], const double b[6], double out[6]);
void se3_pose_difference(const double a[6], const double b[6], double out[6]);
/// Relative pose of b seen from a: out = vec(T(a)⁻¹·T(b)).
void se3_pose_between(const double a[6], const double b[6], double out[6]);

/// A state with the given pose and zero twist and acceleration.
void se3_state_from_pose(const double pose[6], se3_state_t *out);

/// 1 if all n values are finite, else 0 (n <= 0: 1; v NULL with n > 0: 0).
/// The void functions above do not check: NaN/inf in the input propagate to
/// the outputs that depend on it; check at the boundary with this.
int se3_all_finite(const double *v, int n);

#ifdef __cplusplus
}
#endif
#endif /* SE3_H */
