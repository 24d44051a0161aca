/// @file se3.c
/// Implementation of se3.h: poses (intrinsic XYZ Euler), rigid transforms and
/// the ⊕ / ⊖ frame-state operators. Portable C99, no heap, no globals.
#include "se3/se3.h"

#include <math.h>
#include <string.h>

/// Below this |cos ϑ| the XYZ decomposition treats the rotation as gimbal
/// locked (header contract of se3_pose_from_tf).
#define SE3_DECOMP_LOCK_COS 1e-12

static const double se3_pi = 3.14159265358979323846;

/* ---- small 3-vector / 3×3 helpers (row-major R[row][col]) ---- */

// Rotations are passed as the se3_tf_t that holds them: a `const double[3][3]`
// parameter would not accept a non-const matrix without a diagnostic in
// ISO C before C23 (-Wpedantic), which firmware builds may enable.

/// y = T.R·x (y may alias x).
static void rot_apply(const se3_tf_t *T, const double x[3], double y[3]) {
  double t0 = T->R[0][0] * x[0] + T->R[0][1] * x[1] + T->R[0][2] * x[2];
  double t1 = T->R[1][0] * x[0] + T->R[1][1] * x[1] + T->R[1][2] * x[2];
  double t2 = T->R[2][0] * x[0] + T->R[2][1] * x[1] + T->R[2][2] * x[2];
  y[0] = t0;
  y[1] = t1;
  y[2] = t2;
}

/// y = T.Rᵀ·x (y may alias x).
static void rot_apply_t(const se3_tf_t *T, const double x[3], double y[3]) {
  double t0 = T->R[0][0] * x[0] + T->R[1][0] * x[1] + T->R[2][0] * x[2];
  double t1 = T->R[0][1] * x[0] + T->R[1][1] * x[1] + T->R[2][1] * x[2];
  double t2 = T->R[0][2] * x[0] + T->R[1][2] * x[1] + T->R[2][2] * x[2];
  y[0] = t0;
  y[1] = t1;
  y[2] = t2;
}

static void mat_mul(const double A[3][3], const double B[3][3], double C[3][3]) {
  double t[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      t[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
    }
  }
  memcpy(C, t, sizeof t);
}

static void cross(const double a[3], const double b[3], double c[3]) {
  double t0 = a[1] * b[2] - a[2] * b[1];
  double t1 = a[2] * b[0] - a[0] * b[2];
  double t2 = a[0] * b[1] - a[1] * b[0];
  c[0] = t0;
  c[1] = t1;
  c[2] = t2;
}

/// Wraps atan2's −π to +π so angles lie in (−π, π].
static double wrap_pi(double a) { return (a <= -se3_pi) ? a + 2.0 * se3_pi : a; }

/* ---- transforms ---- */

void se3_tf_identity(se3_tf_t *out) {
  memset(out, 0, sizeof *out);
  out->R[0][0] = out->R[1][1] = out->R[2][2] = 1.0;
}

void se3_rot_from_rpy(const double rpy[3], double R[3][3]) {
  const double cf = cos(rpy[0]), sf = sin(rpy[0]);
  const double ct = cos(rpy[1]), st = sin(rpy[1]);
  const double cp = cos(rpy[2]), sp = sin(rpy[2]);
  // Rx(φ)·Ry(ϑ)·Rz(ψ), expanded.
  R[0][0] = ct * cp;
  R[0][1] = -ct * sp;
  R[0][2] = st;
  R[1][0] = cf * sp + sf * st * cp;
  R[1][1] = cf * cp - sf * st * sp;
  R[1][2] = -sf * ct;
  R[2][0] = sf * sp - cf * st * cp;
  R[2][1] = sf * cp + cf * st * sp;
  R[2][2] = cf * ct;
}

void se3_rpy_from_rot(const double R[3][3], double rpy[3]) {
  if (!se3_all_finite(&R[0][0], 9)) {
    rpy[0] = rpy[1] = rpy[2] = NAN;
    return;
  }
  // R = [ cϑcψ            −cϑsψ             sϑ   ]
  //     [ cφsψ + sφsϑcψ    cφcψ − sφsϑsψ   −sφcϑ ]
  //     [ sφsψ − cφsϑcψ    sφcψ + cφsϑsψ    cφcϑ ]
  // φ from the last column; then ϑ and ψ from Rx(φ)ᵀ·R = Ry(ϑ)·Rz(ψ), which
  // keeps the triple consistent (maps back to R to rounding) even close to
  // the singularity, where φ and ψ individually become ill-conditioned.
  const double ct = hypot(R[1][2], R[2][2]);
  double phi, theta, psi;
  if (ct < SE3_DECOMP_LOCK_COS) {
    // Gimbal lock: only φ ± ψ is defined. ψ = 0 (as scipy does); with ψ = 0,
    // R[1][1] = cφ and R[2][1] = sφ whatever the sign of sϑ.
    psi = 0.0;
    phi = atan2(R[2][1], R[1][1]);
    theta = atan2(R[0][2], ct);
  } else {
    phi = atan2(-R[1][2], R[2][2]);
    // cos φ, sin φ without trig: (R22, −R12) = cϑ·(cφ, sφ) with cϑ = ct > 0.
    const double cf = R[2][2] / ct, sf = -R[1][2] / ct;
    // Row 1 of Rx(φ)ᵀ·R is [sψ, cψ, 0], and its (2,2) entry is cϑ = ct.
    const double sp = cf * R[1][0] + sf * R[2][0];
    const double cp = cf * R[1][1] + sf * R[2][1];
    psi = atan2(sp, cp);
    theta = atan2(R[0][2], ct);
  }
  rpy[0] = wrap_pi(phi);
  rpy[1] = theta;
  rpy[2] = wrap_pi(psi);
}

void se3_tf_from_pose(const double pose[6], se3_tf_t *out) {
  se3_rot_from_rpy(&pose[3], out->R);
  out->p_m[0] = pose[0];
  out->p_m[1] = pose[1];
  out->p_m[2] = pose[2];
}

void se3_pose_from_tf(const se3_tf_t *T, double pose[6]) {
  double rpy[3];
  se3_rpy_from_rot(T->R, rpy);
  pose[0] = T->p_m[0];
  pose[1] = T->p_m[1];
  pose[2] = T->p_m[2];
  pose[3] = rpy[0];
  pose[4] = rpy[1];
  pose[5] = rpy[2];
}

void se3_tf_mul(const se3_tf_t *a, const se3_tf_t *b, se3_tf_t *out) {
  se3_tf_t t;
  mat_mul(a->R, b->R, t.R);
  rot_apply(a, b->p_m, t.p_m);
  for (int i = 0; i < 3; ++i) t.p_m[i] += a->p_m[i];
  *out = t;
}

void se3_tf_inv(const se3_tf_t *a, se3_tf_t *out) {
  se3_tf_t t;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) t.R[i][j] = a->R[j][i];
  }
  rot_apply_t(a, a->p_m, t.p_m);
  for (int i = 0; i < 3; ++i) t.p_m[i] = -t.p_m[i];
  *out = t;
}

void se3_tf_apply(const se3_tf_t *T, const double x[3], double y[3]) {
  double t[3];
  rot_apply(T, x, t);
  y[0] = t[0] + T->p_m[0];
  y[1] = t[1] + T->p_m[1];
  y[2] = t[2] + T->p_m[2];
}

/* ---- Euler-rate Jacobian ---- */

void se3_euler_rate_jacobian(const double rpy[3], double J[3][3]) {
  const double cf = cos(rpy[0]), sf = sin(rpy[0]);
  const double ct = cos(rpy[1]), st = sin(rpy[1]);
  J[0][0] = 1.0;
  J[0][1] = 0.0;
  J[0][2] = st;
  J[1][0] = 0.0;
  J[1][1] = cf;
  J[1][2] = -sf * ct;
  J[2][0] = 0.0;
  J[2][1] = sf;
  J[2][2] = cf * ct;
}

se3_status_t se3_euler_rate_jacobian_inv(const double rpy[3], double min_cos, double Jinv[3][3]) {
  if (!se3_all_finite(rpy, 3) || isnan(min_cos)) return SE3_ERR_NONFINITE;
  const double cf = cos(rpy[0]), sf = sin(rpy[0]);
  const double ct = cos(rpy[1]), st = sin(rpy[1]);
  // `!(x >= y)` also refuses ct == 0 with min_cos <= 0; the finiteness check
  // refuses a subnormal cos ϑ whose reciprocal overflows.
  if (!(fabs(ct) >= min_cos) || ct == 0.0) return SE3_ERR_SINGULAR;
  const double ict = 1.0 / ct;
  if (!isfinite(ict)) return SE3_ERR_SINGULAR;
  const double tt = st * ict;
  //        [ 1   sφ·tϑ   −cφ·tϑ ]
  // J⁻¹ =  [ 0   cφ       sφ    ]
  //        [ 0  −sφ/cϑ    cφ/cϑ ]
  Jinv[0][0] = 1.0;
  Jinv[0][1] = sf * tt;
  Jinv[0][2] = -cf * tt;
  Jinv[1][0] = 0.0;
  Jinv[1][1] = cf;
  Jinv[1][2] = sf;
  Jinv[2][0] = 0.0;
  Jinv[2][1] = -sf * ict;
  Jinv[2][2] = cf * ict;
  return SE3_OK;
}

se3_status_t se3_euler_rates_from_omega(const double rpy[3], const double omega[3], double min_cos,
                                        double rates[3]) {
  if (!se3_all_finite(omega, 3)) return SE3_ERR_NONFINITE;
  double Jinv[3][3];
  se3_status_t st = se3_euler_rate_jacobian_inv(rpy, min_cos, Jinv);
  if (st != SE3_OK) return st;
  double r[3];
  for (int i = 0; i < 3; ++i) {
    r[i] = Jinv[i][0] * omega[0] + Jinv[i][1] * omega[1] + Jinv[i][2] * omega[2];
  }
  if (!se3_all_finite(r, 3)) return SE3_ERR_NONFINITE;  // overflow of huge ω / small cos ϑ
  rates[0] = r[0];
  rates[1] = r[1];
  rates[2] = r[2];
  return SE3_OK;
}

/* ---- frame-state operators ---- */

void se3_compose(const se3_state_t *a, const se3_state_t *b, se3_state_t *out) {
  se3_tf_t Ta, Tb, Tc;
  se3_tf_from_pose(a->pose, &Ta);
  se3_tf_from_pose(b->pose, &Tb);
  se3_tf_mul(&Ta, &Tb, &Tc);

  const double *va = &a->twist[0], *wa = &a->twist[3];
  const double *aa = &a->accel[0], *ala = &a->accel[3];
  double r[3], wb[3], vb[3], ab[3], alb[3], t1[3], t2[3];
  rot_apply(&Ta, b->pose, r);  // r = R_a·p_b
  rot_apply(&Ta, &b->twist[3], wb);
  rot_apply(&Ta, &b->twist[0], vb);
  rot_apply(&Ta, &b->accel[0], ab);
  rot_apply(&Ta, &b->accel[3], alb);

  se3_state_t c;
  se3_pose_from_tf(&Tc, c.pose);

  // ω_c = ω_a + ω_b'; v_c = v_a + ω_a × r + v_b'
  double war[3];
  cross(wa, r, war);
  for (int i = 0; i < 3; ++i) {
    c.twist[3 + i] = wa[i] + wb[i];
    c.twist[i] = va[i] + war[i] + vb[i];
  }
  // α_c = α_a + R_a·α_b + ω_a × ω_b'
  cross(wa, wb, t1);
  for (int i = 0; i < 3; ++i) c.accel[3 + i] = ala[i] + alb[i] + t1[i];
  // a_c = a_a + α_a × r + ω_a × (ω_a × r) + 2·ω_a × v_b' + R_a·a_b
  double acc[3];
  cross(ala, r, acc);
  cross(wa, war, t1);
  cross(wa, vb, t2);
  for (int i = 0; i < 3; ++i) c.accel[i] = aa[i] + acc[i] + t1[i] + 2.0 * t2[i] + ab[i];

  *out = c;
}

void se3_difference(const se3_state_t *a, const se3_state_t *b, se3_state_t *out) {
  se3_tf_t Ta, Tb, Tbi, Tc;
  se3_tf_from_pose(a->pose, &Ta);
  se3_tf_from_pose(b->pose, &Tb);
  se3_tf_inv(&Tb, &Tbi);
  se3_tf_mul(&Ta, &Tbi, &Tc);

  const double *va = &a->twist[0], *wa = &a->twist[3];
  const double *aa = &a->accel[0], *ala = &a->accel[3];
  double r[3], wb[3], vb[3], ab[3], alb[3], t1[3], t2[3];
  rot_apply(&Tc, b->pose, r);  // r = R_c·p_b
  rot_apply(&Tc, &b->twist[3], wb);
  rot_apply(&Tc, &b->twist[0], vb);
  rot_apply(&Tc, &b->accel[0], ab);
  rot_apply(&Tc, &b->accel[3], alb);

  se3_state_t c;
  se3_pose_from_tf(&Tc, c.pose);

  // ω_c = ω_a − R_c·ω_b; v_c = v_a − ω_c × r − R_c·v_b
  double wc[3], wcr[3];
  for (int i = 0; i < 3; ++i) wc[i] = wa[i] - wb[i];
  cross(wc, r, wcr);
  for (int i = 0; i < 3; ++i) {
    c.twist[3 + i] = wc[i];
    c.twist[i] = va[i] - wcr[i] - vb[i];
  }
  // α_c = α_a − R_c·α_b − ω_c × (R_c·ω_b)
  double alc[3];
  cross(wc, wb, t1);
  for (int i = 0; i < 3; ++i) alc[i] = ala[i] - alb[i] - t1[i];
  // a_c = a_a − α_c × r − ω_c × (ω_c × r) − 2·ω_c × (R_c·v_b) − R_c·a_b
  double acc[3];
  cross(alc, r, acc);
  cross(wc, wcr, t1);
  cross(wc, vb, t2);
  for (int i = 0; i < 3; ++i) {
    c.accel[3 + i] = alc[i];
    c.accel[i] = aa[i] - acc[i] - t1[i] - 2.0 * t2[i] - ab[i];
  }

  *out = c;
}

/* ---- pose shorthands ---- */

void se3_pose_compose(const double a[6], const double b[6], double out[6]) {
  se3_tf_t Ta, Tb;
  se3_tf_from_pose(a, &Ta);
  se3_tf_from_pose(b, &Tb);
  se3_tf_mul(&Ta, &Tb, &Ta);
  se3_pose_from_tf(&Ta, out);
}

void se3_pose_difference(const double a[6], const double b[6], double out[6]) {
  se3_tf_t Ta, Tb;
  se3_tf_from_pose(a, &Ta);
  se3_tf_from_pose(b, &Tb);
  se3_tf_inv(&Tb, &Tb);
  se3_tf_mul(&Ta, &Tb, &Ta);
  se3_pose_from_tf(&Ta, out);
}

void se3_pose_between(const double a[6], const double b[6], double out[6]) {
  se3_tf_t Ta, Tb;
  se3_tf_from_pose(a, &Ta);
  se3_tf_from_pose(b, &Tb);
  se3_tf_inv(&Ta, &Ta);
  se3_tf_mul(&Ta, &Tb, &Ta);
  se3_pose_from_tf(&Ta, out);
}

void se3_state_from_pose(const double pose[6], se3_state_t *out) {
  double p[6];
  memcpy(p, pose, sizeof p);  // pose may point into *out
  memset(out, 0, sizeof *out);
  memcpy(out->pose, p, sizeof p);
}

int se3_all_finite(const double *v, int n) {
  if (n > 0 && v == NULL) return 0;
  for (int i = 0; i < n; ++i) {
    if (!isfinite(v[i])) return 0;
  }
  return 1;
}
