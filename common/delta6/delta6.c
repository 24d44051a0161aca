/// @file delta6.c
/// Delta6 kinematic and wrench model, double precision (see delta6.h and
/// README.md). Everything is computed in the sensor frame, in metres:
/// leg i (i = 0, 1, 2) lies along the horizontal unit vector u_i at 0°, 120°,
/// 240° about z; its elbow, shifted inwards by the platform radius e, is
///   c_i(θ) = (t + rf·cos θ'_i)·u_i + (z_off + rf·sin θ'_i)·e_z,
///   θ'_i = θ_i + θ_off,  t = f − e,
/// and the TCP p satisfies |p − c_i| = re for the three legs. This is the
/// SDK's delta-frame construction mapped by x = −y0, y = x0, z = z_off − z0.
#include "delta6/delta6.h"

#include "se3/se3.h"

#include <math.h>
#include <stddef.h>

#define D6_PI 3.14159265358979323846
#define D6_SQRT3_2 0.86602540378443864676
/// Below this |cos| an Euler extraction is treated as gimbal-locked.
#define D6_GIMBAL_EPS 1e-12
/// Largest joint change of one Newton step (rad).
#ifndef D6_NEWTON_MAX_STEP_RAD
#define D6_NEWTON_MAX_STEP_RAD 0.25
#endif

/// Geometry in metres (converted from the parameter struct once per call).
typedef struct {
  double rf, re, t, zoff, off;
} d6_geo_t;

/// Horizontal leg directions u_i = (cos, sin) of 0°, 120°, 240°.
static const double d6_ux[3] = {1.0, -0.5, -0.5};
static const double d6_uy[3] = {0.0, D6_SQRT3_2, -D6_SQRT3_2};

/// Translation state of the mechanism at θ1..θ3: TCP, elbows, their
/// derivatives, and the leg scalars b_i = (p − c_i)·∂c_i/∂θ_i.
typedef struct {
  double p[3];
  double c[3][3];   ///< elbow (shifted) c_i
  double dc[3][3];  ///< ∂c_i/∂θ_i
  double ddc[3][3]; ///< ∂²c_i/∂θ_i²
  double d[3][3];   ///< p − c_i (rod vectors, length re)
  double b[3];      ///< d_i · dc_i
} d6_trans_t;

static int d6_finite(const double *v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!isfinite(v[i])) {
      return 0;
    }
  }
  return 1;
}

static void d6_geo(const d6_params_t *p, d6_geo_t *g) {
  g->rf = p->rf_mm / 1000.0;
  g->re = p->re_mm / 1000.0;
  g->t = (p->f_mm - p->e_mm) / 1000.0;
  g->zoff = p->z_offset_mm / 1000.0;
  g->off = p->theta_offset_rad;
}

void d6_params_default(d6_params_t *p) {
  if (p == NULL) {
    return;
  }
  p->rf_mm = 40.0;
  p->re_mm = 120.0;
  p->f_mm = 72.0;
  p->e_mm = 21.24;
  p->theta_offset_rad = D6_PI / 6.0;
  p->z_offset_mm = 33.0 + 30.0;
  p->k_s_nm_per_rad = 0.639236;
  p->variant = D6_VARIANT_ORIGINAL;
  for (int i = 0; i < D6_JOINTS; ++i) {
    p->joint_sign[i] = (int8_t)(i < 3 ? 1 : -1);
    p->theta_min_rad[i] = -D6_THETA_LIMIT_RAD;
    p->theta_max_rad[i] = D6_THETA_LIMIT_RAD;
  }
}

static int d6_streq(const char *a, const char *b) {
  while (*a != '\0' && *a == *b) {
    ++a;
    ++b;
  }
  return *a == *b;
}

d6_status_t d6_variant_from_name(const char *name, d6_variant_t *out) {
  if (name == NULL || out == NULL) {
    return D6_ERR_PARAM;
  }
  if (d6_streq(name, "original")) {
    *out = D6_VARIANT_ORIGINAL;
    return D6_OK;
  }
  if (d6_streq(name, "double-springs-roll-pitch")) {
    *out = D6_VARIANT_DOUBLE_SPRINGS_ROLL_PITCH;
    return D6_OK;
  }
  return D6_ERR_PARAM;
}

const char *d6_variant_name(d6_variant_t v) {
  switch (v) {
  case D6_VARIANT_ORIGINAL:
    return "original";
  case D6_VARIANT_DOUBLE_SPRINGS_ROLL_PITCH:
    return "double-springs-roll-pitch";
  }
  return "unknown";
}

const char *d6_status_str(d6_status_t s) {
  switch (s) {
  case D6_OK:
    return "ok";
  case D6_ERR_NONFINITE:
    return "non-finite";
  case D6_ERR_UNREACHABLE:
    return "unreachable";
  case D6_ERR_OUT_OF_RANGE:
    return "out-of-range";
  case D6_ERR_NOT_CONVERGED:
    return "not-converged";
  case D6_ERR_SINGULAR:
    return "singular";
  case D6_ERR_PARAM:
    return "bad-parameter";
  }
  return "unknown";
}

d6_status_t d6_params_validate(const d6_params_t *p) {
  if (p == NULL) {
    return D6_ERR_PARAM;
  }
  const double v[7] = {p->rf_mm, p->re_mm, p->f_mm, p->e_mm, p->theta_offset_rad, p->z_offset_mm,
                       p->k_s_nm_per_rad};
  if (!d6_finite(v, 7) || !d6_finite(p->theta_min_rad, D6_JOINTS) ||
      !d6_finite(p->theta_max_rad, D6_JOINTS)) {
    return D6_ERR_PARAM;
  }
  if (!(p->rf_mm > 0.0) || !(p->re_mm > p->rf_mm) || !(p->e_mm >= 0.0) || !(p->f_mm > p->e_mm) ||
      !(p->k_s_nm_per_rad > 0.0)) {
    return D6_ERR_PARAM;
  }
  if (p->variant != D6_VARIANT_ORIGINAL && p->variant != D6_VARIANT_DOUBLE_SPRINGS_ROLL_PITCH) {
    return D6_ERR_PARAM;
  }
  for (int i = 0; i < D6_JOINTS; ++i) {
    if ((p->joint_sign[i] != 1 && p->joint_sign[i] != -1) ||
        !(p->theta_min_rad[i] < p->theta_max_rad[i])) {
      return D6_ERR_PARAM;
    }
  }
  return D6_OK;
}

double d6_joint_stiffness(const d6_params_t *p, int i) {
  if (p->variant == D6_VARIANT_DOUBLE_SPRINGS_ROLL_PITCH && (i == 3 || i == 4)) {
    return 2.0 * p->k_s_nm_per_rad;
  }
  return p->k_s_nm_per_rad;
}

void d6_theta_from_counts(const d6_params_t *p, const int32_t counts[D6_JOINTS],
                          double theta_rad[D6_JOINTS]) {
  for (int i = 0; i < D6_JOINTS; ++i) {
    const double turns = (double)counts[i] / D6_COUNTS_PER_TURN_SDK;
    theta_rad[i] = (double)p->joint_sign[i] * (turns * (2.0 * D6_PI));
  }
}

d6_status_t d6_check_range(const d6_params_t *p, const double theta_rad[D6_JOINTS]) {
  if (!d6_finite(theta_rad, D6_JOINTS)) {
    return D6_ERR_NONFINITE;
  }
  for (int i = 0; i < D6_JOINTS; ++i) {
    if (theta_rad[i] < p->theta_min_rad[i] || theta_rad[i] > p->theta_max_rad[i]) {
      return D6_ERR_OUT_OF_RANGE;
    }
  }
  return D6_OK;
}

/* ---------------------------------------------------------------------------
 * Small linear algebra
 * ------------------------------------------------------------------------- */

static double d6_dot3(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void d6_cross3(const double a[3], const double b[3], double out[3]) {
  const double x = a[1] * b[2] - a[2] * b[1];
  const double y = a[2] * b[0] - a[0] * b[2];
  const double z = a[0] * b[1] - a[1] * b[0];
  out[0] = x;
  out[1] = y;
  out[2] = z;
}

/// Inverse of a 3x3 matrix by the adjugate; 0 if singular. (Matrix inputs of
/// the static helpers are not const-qualified: C99 does not convert
/// double (*)[3] to const double (*)[3] implicitly; they are not written.)
static int d6_inv3(double m[3][3], double inv[3][3]) {
  const double c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
  const double c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
  const double c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
  const double det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
  if (!(fabs(det) > 0.0) || !isfinite(det)) {
    return 0;
  }
  const double id = 1.0 / det;
  inv[0][0] = c00 * id;
  inv[1][0] = c01 * id;
  inv[2][0] = c02 * id;
  inv[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * id;
  inv[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * id;
  inv[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * id;
  inv[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * id;
  inv[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * id;
  inv[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * id;
  return 1;
}

/// Solves A·x = rhs (6x6, A destroyed) by Gaussian elimination with partial
/// pivoting; 0 if a pivot is below rel_eps times the largest entry.
static int d6_solve6(double A[6][6], double rhs[6], double x[6]) {
  double amax = 0.0;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      if (fabs(A[i][j]) > amax) {
        amax = fabs(A[i][j]);
      }
    }
  }
  if (!(amax > 0.0) || !isfinite(amax)) {
    return 0;
  }
  const double tiny = amax * 1e-14;
  for (int k = 0; k < 6; ++k) {
    int piv = k;
    for (int i = k + 1; i < 6; ++i) {
      if (fabs(A[i][k]) > fabs(A[piv][k])) {
        piv = i;
      }
    }
    if (!(fabs(A[piv][k]) > tiny)) {
      return 0;
    }
    if (piv != k) {
      for (int j = k; j < 6; ++j) {
        const double tmp = A[k][j];
        A[k][j] = A[piv][j];
        A[piv][j] = tmp;
      }
      const double tmp = rhs[k];
      rhs[k] = rhs[piv];
      rhs[piv] = tmp;
    }
    for (int i = k + 1; i < 6; ++i) {
      const double f = A[i][k] / A[k][k];
      if (f != 0.0) {
        for (int j = k + 1; j < 6; ++j) {
          A[i][j] -= f * A[k][j];
        }
        rhs[i] -= f * rhs[k];
      }
    }
  }
  for (int i = 5; i >= 0; --i) {
    double s = rhs[i];
    for (int j = i + 1; j < 6; ++j) {
      s -= A[i][j] * x[j];
    }
    x[i] = s / A[i][i];
  }
  return 1;
}

/* ---------------------------------------------------------------------------
 * Translation: sphere intersection (FK) and per-leg closed form (IK)
 * ------------------------------------------------------------------------- */

/// Elbows at θ1..θ3 and the TCP as the upper intersection of the three
/// spheres (the SDK's lower root in its downward delta frame).
static d6_status_t d6_trans_fk(const d6_geo_t *g, const double th[3], d6_trans_t *s) {
  for (int i = 0; i < 3; ++i) {
    const double a = th[i] + g->off;
    const double sa = sin(a);
    const double ca = cos(a);
    const double rho = g->t + g->rf * ca;
    s->c[i][0] = rho * d6_ux[i];
    s->c[i][1] = rho * d6_uy[i];
    s->c[i][2] = g->zoff + g->rf * sa;
    s->dc[i][0] = -g->rf * sa * d6_ux[i];
    s->dc[i][1] = -g->rf * sa * d6_uy[i];
    s->dc[i][2] = g->rf * ca;
    s->ddc[i][0] = -g->rf * ca * d6_ux[i];
    s->ddc[i][1] = -g->rf * ca * d6_uy[i];
    s->ddc[i][2] = -g->rf * sa;
  }
  // Subtracting sphere 0 from spheres 1 and 2 gives two planes
  // (c_i − c_0)·p = (|c_i|² − |c_0|²)/2; solve them for x, y as affine in z.
  const double n0 = d6_dot3(s->c[0], s->c[0]);
  double dx[2], dy[2], dz[2], h[2];
  for (int k = 0; k < 2; ++k) {
    dx[k] = s->c[k + 1][0] - s->c[0][0];
    dy[k] = s->c[k + 1][1] - s->c[0][1];
    dz[k] = s->c[k + 1][2] - s->c[0][2];
    h[k] = 0.5 * (d6_dot3(s->c[k + 1], s->c[k + 1]) - n0);
  }
  const double det = dx[0] * dy[1] - dy[0] * dx[1];
  if (!(fabs(det) > 1e-18)) {
    return D6_ERR_UNREACHABLE;
  }
  const double bx = (h[0] * dy[1] - h[1] * dy[0]) / det;
  const double ax = (dz[1] * dy[0] - dz[0] * dy[1]) / det;
  const double by = (dx[0] * h[1] - dx[1] * h[0]) / det;
  const double ay = (dx[1] * dz[0] - dx[0] * dz[1]) / det;
  // |p − c_0|² = re² with x = ax·z + bx, y = ay·z + by: A z² + B z + C = 0.
  const double ex = bx - s->c[0][0];
  const double ey = by - s->c[0][1];
  const double qa = ax * ax + ay * ay + 1.0;
  const double qb = 2.0 * (ax * ex + ay * ey - s->c[0][2]);
  const double qc = ex * ex + ey * ey + s->c[0][2] * s->c[0][2] - g->re * g->re;
  const double disc = qb * qb - 4.0 * qa * qc;
  if (!(disc >= 0.0)) {
    return D6_ERR_UNREACHABLE;
  }
  const double sq = sqrt(disc);
  double z;
  if (qb <= 0.0) {
    z = 0.5 * (sq - qb) / qa; // larger root without cancellation
  } else {
    z = -2.0 * qc / (qb + sq);
  }
  s->p[0] = ax * z + bx;
  s->p[1] = ay * z + by;
  s->p[2] = z;
  for (int i = 0; i < 3; ++i) {
    s->d[i][0] = s->p[0] - s->c[i][0];
    s->d[i][1] = s->p[1] - s->c[i][1];
    s->d[i][2] = s->p[2] - s->c[i][2];
    s->b[i] = d6_dot3(s->d[i], s->dc[i]);
  }
  if (!d6_finite(s->p, 3)) {
    return D6_ERR_UNREACHABLE;
  }
  return D6_OK;
}

/// ∂p/∂θ (3x3) from the constraint rows: D·dp = diag(b)·dθ with D rows d_i.
static d6_status_t d6_trans_jacobian(d6_trans_t *s, double Jp[3][3]) {
  double Dinv[3][3];
  if (!d6_inv3(s->d, Dinv)) {
    return D6_ERR_SINGULAR;
  }
  for (int r = 0; r < 3; ++r) {
    for (int j = 0; j < 3; ++j) {
      Jp[r][j] = Dinv[r][j] * s->b[j];
    }
  }
  return D6_OK;
}

/// Crank angle θ_i of one leg for TCP p (the SDK's branch: the elbow with the
/// larger radial coordinate, θ' in (−π/2, 3π/2]).
static d6_status_t d6_leg_ik(const d6_geo_t *g, const double pos[3], int i, double *theta) {
  const double r = pos[0] * d6_ux[i] + pos[1] * d6_uy[i] - g->t;  // radial, from the shifted pivot
  const double s = -pos[0] * d6_uy[i] + pos[1] * d6_ux[i];        // tangential
  const double zz = pos[2] - g->zoff;
  // |p − c|² = re²  ⇔  r·cos θ' + zz·sin θ' = κ.
  const double rho2 = r * r + zz * zz;
  const double kappa = (rho2 + s * s + g->rf * g->rf - g->re * g->re) / (2.0 * g->rf);
  const double rho = sqrt(rho2);
  if (!isfinite(rho) || !isfinite(kappa) || !(rho > 0.0) || !(fabs(kappa) <= rho)) {
    return D6_ERR_UNREACHABLE;
  }
  const double alpha = atan2(zz, r);
  const double delta = acos(kappa / rho);
  double a = (zz > 0.0) ? alpha - delta : alpha + delta;
  if (a <= -0.5 * D6_PI) {
    a += 2.0 * D6_PI;
  } else if (a > 1.5 * D6_PI) {
    a -= 2.0 * D6_PI;
  }
  *theta = a - g->off;
  return D6_OK;
}

/* ---------------------------------------------------------------------------
 * Rotation: (θ6, θ4, θ5) intrinsic ZXY ↔ (roll, pitch, yaw) intrinsic XYZ
 * ------------------------------------------------------------------------- */

/// R = Rz(θ6)·Rx(θ4)·Ry(θ5).
static void d6_rot_zxy(const double th[D6_JOINTS], double R[3][3]) {
  const double sb = sin(th[3]), cb = cos(th[3]);
  const double sc = sin(th[4]), cc = cos(th[4]);
  const double sa = sin(th[5]), ca = cos(th[5]);
  R[0][0] = ca * cc - sa * sb * sc;
  R[0][1] = -sa * cb;
  R[0][2] = ca * sc + sa * sb * cc;
  R[1][0] = sa * cc + ca * sb * sc;
  R[1][1] = ca * cb;
  R[1][2] = sa * sc - ca * sb * cc;
  R[2][0] = -cb * sc;
  R[2][1] = sb;
  R[2][2] = cb * cc;
}

/// Intrinsic XYZ angles (se3's vec_XYZ branch, which is scipy's), with −0
/// turned into +0 so the neutral pose prints as 0.
static void d6_rpy_from_rot(double R[3][3], double rpy[3]) {
  se3_rpy_from_rot((const double(*)[3])R, rpy);
  for (int i = 0; i < 3; ++i) {
    rpy[i] += 0.0;
  }
}

/// (θ4, θ5, θ6) with Rz(θ6)·Rx(θ4)·Ry(θ5) = R, θ4 in [−π/2, π/2]; at the
/// gimbal lock θ5 = 0 (as scipy).
static void d6_zxy_from_rot(double R[3][3], double th456[3]) {
  const double cb = sqrt(R[2][0] * R[2][0] + R[2][2] * R[2][2]);
  th456[0] = atan2(R[2][1], cb);
  if (cb > D6_GIMBAL_EPS) {
    th456[1] = atan2(-R[2][0], R[2][2]);
    th456[2] = atan2(-R[0][1], R[1][1]);
  } else {
    th456[1] = 0.0;
    th456[2] = atan2(R[1][0], R[0][0]);
  }
}

/* ---------------------------------------------------------------------------
 * Public kinematics
 * ------------------------------------------------------------------------- */

d6_status_t d6_neutral_pose(const d6_params_t *p, double pose[6]) {
  static const double zero[D6_JOINTS] = {0, 0, 0, 0, 0, 0};
  return d6_fk(p, zero, pose);
}

d6_status_t d6_fk(const d6_params_t *p, const double theta_rad[D6_JOINTS], double pose[6]) {
  if (d6_params_validate(p) != D6_OK || theta_rad == NULL || pose == NULL) {
    return D6_ERR_PARAM;
  }
  if (!d6_finite(theta_rad, D6_JOINTS)) {
    return D6_ERR_NONFINITE;
  }
  d6_geo_t g;
  d6_geo(p, &g);
  d6_trans_t s;
  const d6_status_t st = d6_trans_fk(&g, theta_rad, &s);
  if (st != D6_OK) {
    return st;
  }
  double R[3][3];
  d6_rot_zxy(theta_rad, R);
  pose[0] = s.p[0];
  pose[1] = s.p[1];
  pose[2] = s.p[2];
  d6_rpy_from_rot(R, pose + 3);
  return d6_finite(pose, 6) ? D6_OK : D6_ERR_NONFINITE;
}

d6_status_t d6_ik(const d6_params_t *p, const double pose[6], double theta_rad[D6_JOINTS]) {
  if (d6_params_validate(p) != D6_OK || theta_rad == NULL || pose == NULL) {
    return D6_ERR_PARAM;
  }
  if (!d6_finite(pose, 6)) {
    return D6_ERR_NONFINITE;
  }
  d6_geo_t g;
  d6_geo(p, &g);
  double th[3];
  for (int i = 0; i < 3; ++i) {
    const d6_status_t st = d6_leg_ik(&g, pose, i, &th[i]);
    if (st != D6_OK) {
      return st;
    }
  }
  double R[3][3], zxy[3];
  se3_rot_from_rpy(pose + 3, R);
  d6_zxy_from_rot(R, zxy);
  theta_rad[0] = th[0];
  theta_rad[1] = th[1];
  theta_rad[2] = th[2];
  theta_rad[3] = zxy[0];
  theta_rad[4] = zxy[1];
  theta_rad[5] = zxy[2];
  return d6_finite(theta_rad, D6_JOINTS) ? D6_OK : D6_ERR_UNREACHABLE;
}

d6_status_t d6_jacobian(const d6_params_t *p, const double theta_rad[D6_JOINTS], double J[6][6]) {
  double pose[6];
  const d6_status_t st = d6_fk(p, theta_rad, pose);
  if (st != D6_OK) {
    return st;
  }
  d6_geo_t g;
  d6_geo(p, &g);
  d6_trans_t s;
  (void)d6_trans_fk(&g, theta_rad, &s);
  double Jp[3][3];
  if (d6_trans_jacobian(&s, Jp) != D6_OK) {
    return D6_ERR_SINGULAR;
  }
  // Space-frame angular velocity per unit joint rate of Rz(θ6)·Rx(θ4)·Ry(θ5):
  // θ4 → Rz(θ6)·e_x, θ5 → R·e_y, θ6 → e_z; then rpy rates = J_XYZ⁻¹·ω.
  double R[3][3];
  d6_rot_zxy(theta_rad, R);
  const double sa = sin(theta_rad[5]), ca = cos(theta_rad[5]);
  const double w[3][3] = {{ca, sa, 0.0}, {R[0][1], R[1][1], R[2][1]}, {0.0, 0.0, 1.0}};
  const double sf = sin(pose[3]), cf = cos(pose[3]);
  const double st_ = sin(pose[4]), ct = cos(pose[4]);
  if (!(fabs(ct) > D6_GIMBAL_EPS)) {
    return D6_ERR_SINGULAR;
  }
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      J[r][c] = 0.0;
    }
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      J[r][c] = Jp[r][c];
    }
  }
  for (int k = 0; k < 3; ++k) {
    const double *om = w[k];
    const double psi_dot = (-sf * om[1] + cf * om[2]) / ct;
    J[3][3 + k] = om[0] - st_ * psi_dot;
    J[4][3 + k] = cf * om[1] + sf * om[2];
    J[5][3 + k] = psi_dot;
  }
  return D6_OK;
}

d6_status_t d6_ik_jacobian(const d6_params_t *p, const double theta_rad[D6_JOINTS],
                           double Jik[6][6]) {
  double J[6][6];
  const d6_status_t st = d6_jacobian(p, theta_rad, J);
  if (st != D6_OK) {
    return st;
  }
  double a[3][3], b[3][3], ai[3][3], bi[3][3];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      a[r][c] = J[r][c];
      b[r][c] = J[3 + r][3 + c];
    }
  }
  if (!d6_inv3(a, ai) || !d6_inv3(b, bi)) {
    return D6_ERR_SINGULAR;
  }
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      Jik[r][c] = 0.0;
    }
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      Jik[r][c] = ai[r][c];
      Jik[3 + r][3 + c] = bi[r][c];
    }
  }
  return D6_OK;
}

/* ---------------------------------------------------------------------------
 * Wrench
 * ------------------------------------------------------------------------- */

/// W(θ) with τ_i = k_i·θ_i, and optionally ∂W/∂θ and the pose.
static d6_status_t d6_wrench_eval(const d6_params_t *p, const d6_geo_t *g,
                                  const double th[D6_JOINTS], double W[6], double Jw[6][6],
                                  double pose_or_null[6]) {
  d6_trans_t s;
  const d6_status_t st = d6_trans_fk(g, th, &s);
  if (st != D6_OK) {
    return st;
  }
  double k[D6_JOINTS], tau[D6_JOINTS];
  for (int i = 0; i < D6_JOINTS; ++i) {
    k[i] = d6_joint_stiffness(p, i);
    tau[i] = k[i] * th[i];
  }
  // Base-frame force F = J_ikᵀ·τ = Σ τ_i·d_i / b_i (virtual work; the SDK's
  // sum of rod forces along the rods).
  double ib[3];
  for (int i = 0; i < 3; ++i) {
    if (!(fabs(s.b[i]) > 1e-15)) {
      return D6_ERR_SINGULAR;
    }
    ib[i] = 1.0 / s.b[i];
  }
  double F[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < 3; ++i) {
    const double f = tau[i] * ib[i];
    F[0] += f * s.d[i][0];
    F[1] += f * s.d[i][1];
    F[2] += f * s.d[i][2];
  }
  const double M[3] = {tau[3], tau[4], tau[5]};
  double R[3][3];
  d6_rot_zxy(th, R);
  double FT[3], MT[3];
  for (int r = 0; r < 3; ++r) {
    FT[r] = R[0][r] * F[0] + R[1][r] * F[1] + R[2][r] * F[2];
    MT[r] = R[0][r] * M[0] + R[1][r] * M[1] + R[2][r] * M[2];
  }
  for (int r = 0; r < 3; ++r) {
    W[r] = FT[r];
    W[3 + r] = MT[r];
  }
  if (!d6_finite(W, 6)) {
    return D6_ERR_NONFINITE; // θ so large that the wrench overflows
  }
  if (pose_or_null != NULL) {
    pose_or_null[0] = s.p[0];
    pose_or_null[1] = s.p[1];
    pose_or_null[2] = s.p[2];
    d6_rpy_from_rot(R, pose_or_null + 3);
  }
  if (Jw == NULL) {
    return D6_OK;
  }
  double Jp[3][3];
  if (d6_trans_jacobian(&s, Jp) != D6_OK) {
    return D6_ERR_SINGULAR;
  }
  // ∂F/∂θ_j = k_j·d_j/b_j + Σ_i τ_i·[∂d_i/∂θ_j / b_i − d_i·(∂b_i/∂θ_j)/b_i²],
  // ∂d_i/∂θ_j = Jp[:,j] − δ_ij·dc_i, ∂b_i/∂θ_j = ∂d_i/∂θ_j·dc_i + δ_ij·d_i·ddc_i.
  double dF[3][3];
  for (int j = 0; j < 3; ++j) {
    const double jp[3] = {Jp[0][j], Jp[1][j], Jp[2][j]};
    for (int r = 0; r < 3; ++r) {
      dF[r][j] = k[j] * s.d[j][r] * ib[j];
    }
    for (int i = 0; i < 3; ++i) {
      double dd[3] = {jp[0], jp[1], jp[2]};
      if (i == j) {
        dd[0] -= s.dc[i][0];
        dd[1] -= s.dc[i][1];
        dd[2] -= s.dc[i][2];
      }
      double db = d6_dot3(dd, s.dc[i]);
      if (i == j) {
        db += d6_dot3(s.d[i], s.ddc[i]);
      }
      const double f = tau[i] * ib[i];
      const double fb = f * ib[i] * db;
      for (int r = 0; r < 3; ++r) {
        dF[r][j] += f * dd[r] - fb * s.d[i][r];
      }
    }
  }
  // Rotation: ∂R/∂θ_k = R·[ω_k]× with body-frame ω: θ4 → Ry(θ5)ᵀ·e_x,
  // θ5 → e_y, θ6 → Rᵀ·e_z; then ∂(Rᵀv)/∂θ_k = (Rᵀv) × ω_k.
  const double s5 = sin(th[4]), c5 = cos(th[4]);
  const double om[3][3] = {{c5, 0.0, s5}, {0.0, 1.0, 0.0}, {R[2][0], R[2][1], R[2][2]}};
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      Jw[r][c] = 0.0;
    }
  }
  for (int r = 0; r < 3; ++r) {
    for (int j = 0; j < 3; ++j) {
      Jw[r][j] = R[0][r] * dF[0][j] + R[1][r] * dF[1][j] + R[2][r] * dF[2][j];
    }
  }
  for (int kk = 0; kk < 3; ++kk) {
    double cf[3], cm[3];
    d6_cross3(FT, om[kk], cf);
    d6_cross3(MT, om[kk], cm);
    for (int r = 0; r < 3; ++r) {
      Jw[r][3 + kk] = cf[r];
      // Rᵀ·∂M/∂θ_k: M = (k4θ4, k5θ5, k6θ6), so column k of Rᵀ scaled by k.
      Jw[3 + r][3 + kk] = cm[r] + R[kk][r] * k[3 + kk];
    }
  }
  return D6_OK;
}

d6_status_t d6_wrench(const d6_params_t *p, const double theta_rad[D6_JOINTS],
                      double wrench_tcp[6], double pose_or_null[6]) {
  if (d6_params_validate(p) != D6_OK || theta_rad == NULL || wrench_tcp == NULL) {
    return D6_ERR_PARAM;
  }
  if (!d6_finite(theta_rad, D6_JOINTS)) {
    return D6_ERR_NONFINITE;
  }
  d6_geo_t g;
  d6_geo(p, &g);
  return d6_wrench_eval(p, &g, theta_rad, wrench_tcp, NULL, pose_or_null);
}

d6_status_t d6_wrench_from_torque(const d6_params_t *p, const double tau_nm[D6_JOINTS],
                                  double wrench_tcp[6]) {
  if (d6_params_validate(p) != D6_OK || tau_nm == NULL || wrench_tcp == NULL) {
    return D6_ERR_PARAM;
  }
  if (!d6_finite(tau_nm, D6_JOINTS)) {
    return D6_ERR_NONFINITE;
  }
  double th[D6_JOINTS];
  for (int i = 0; i < D6_JOINTS; ++i) {
    th[i] = tau_nm[i] / d6_joint_stiffness(p, i);
  }
  return d6_wrench(p, th, wrench_tcp, NULL);
}

d6_status_t d6_wrench_jacobian(const d6_params_t *p, const double theta_rad[D6_JOINTS],
                               double Jw[6][6]) {
  if (d6_params_validate(p) != D6_OK || theta_rad == NULL || Jw == NULL) {
    return D6_ERR_PARAM;
  }
  if (!d6_finite(theta_rad, D6_JOINTS)) {
    return D6_ERR_NONFINITE;
  }
  d6_geo_t g;
  d6_geo(p, &g);
  double W[6];
  return d6_wrench_eval(p, &g, theta_rad, W, Jw, NULL);
}

/* ---------------------------------------------------------------------------
 * Inverse wrench map: Newton on θ with the analytic ∂W/∂θ
 * ------------------------------------------------------------------------- */

void d6_solver_opts_default(d6_solver_opts_t *o) {
  if (o == NULL) {
    return;
  }
  o->max_iterations = 20;
  o->tol_force_n = 1e-9;
  o->tol_moment_nm = 1e-11;
}

/// Residual measures: ∞-norm (mixed units) and the tolerance-scaled squared
/// 2-norm used as the line-search merit.
static void d6_residual(const double W[6], const double target[6], const d6_solver_opts_t *o,
                        double r[6], double *inf_norm, double *merit, int *within_tol) {
  double inf = 0.0, m = 0.0;
  int ok = 1;
  for (int i = 0; i < 6; ++i) {
    r[i] = W[i] - target[i];
    const double a = fabs(r[i]);
    const double tol = i < 3 ? o->tol_force_n : o->tol_moment_nm;
    if (a > inf) {
      inf = a;
    }
    if (!(a <= tol)) {
      ok = 0;
    }
    m += (r[i] / tol) * (r[i] / tol);
  }
  *inf_norm = inf;
  *merit = m;
  *within_tol = ok;
}

/// The Newton step for the residual r at the wrench Jacobian Jw: solves
/// Jw·step = −r (the one linear solve of the inverse map); 0 when singular.
static int d6_newton_step(const double Jw[6][6], const double r[6], double step[6]) {
  double A[6][6], rhs[6];
  for (int i = 0; i < 6; ++i) {
    rhs[i] = -r[i];
    for (int j = 0; j < 6; ++j) {
      A[i][j] = Jw[i][j];
    }
  }
  return d6_solve6(A, rhs, step);
}

/// The state of the inverse-map iteration at the current θ.
typedef struct {
  double th[D6_JOINTS], W[6], Jw[6][6], pose[6], r[6];
  double inf, merit;
  int conv;
} d6_newton_t;

/// Evaluates the model at th (Jacobian when want_jacobian) and the residual
/// against target into *s; D6_OK or the model's status.
static d6_status_t d6_newton_eval(const d6_params_t *p, const d6_geo_t *g, const double th[D6_JOINTS],
                                  const double target[6], const d6_solver_opts_t *o, int want_jacobian,
                                  d6_newton_t *s) {
  const d6_status_t e = d6_wrench_eval(p, g, th, s->W, want_jacobian ? s->Jw : NULL, s->pose);
  if (e != D6_OK) return e;
  for (int i = 0; i < D6_JOINTS; ++i) {
    s->th[i] = th[i];
  }
  d6_residual(s->W, target, o, s->r, &s->inf, &s->merit, &s->conv);
  return D6_OK;
}

/// One damped Newton iteration from *s: the step limited to
/// D6_NEWTON_MAX_STEP_RAD per joint (keeps a cold start from a corner wrench
/// from jumping to a far branch of the model), then backtracking (full step
/// unless it leaves the model's domain or raises the merit; halved at most 12
/// times). 1 when a step was taken, 0 when none lowers the merit, −1 singular.
static int d6_newton_iterate(const d6_params_t *p, const d6_geo_t *g, const double target[6],
                             const d6_solver_opts_t *o, d6_newton_t *s) {
  double step[6];
  if (!d6_newton_step(s->Jw, s->r, step)) return -1;
  double smax = 0.0;
  for (int i = 0; i < D6_JOINTS; ++i) {
    smax = fmax(smax, fabs(step[i]));
  }
  if (smax > D6_NEWTON_MAX_STEP_RAD) {
    const double sc = D6_NEWTON_MAX_STEP_RAD / smax;
    for (int i = 0; i < D6_JOINTS; ++i) {
      step[i] *= sc;
    }
  }
  double alpha = 1.0;
  for (int ls = 0; ls < 13; ++ls) {
    double tt[D6_JOINTS];
    for (int i = 0; i < D6_JOINTS; ++i) {
      tt[i] = s->th[i] + alpha * step[i];
    }
    d6_newton_t t;
    if (d6_newton_eval(p, g, tt, target, o, 1, &t) == D6_OK && (t.merit < s->merit || t.conv)) {
      *s = t;
      return 1;
    }
    alpha *= 0.5;
  }
  return 0;
}

/// After convergence: one more full Newton step, kept if it lowers the
/// residual, so the solution is exact to rounding rather than to the tolerance.
static void d6_newton_polish(const d6_params_t *p, const d6_geo_t *g, const double target[6],
                             const d6_solver_opts_t *o, d6_newton_t *s) {
  double step[6];
  if (!d6_newton_step(s->Jw, s->r, step)) return;
  double tt[D6_JOINTS];
  for (int i = 0; i < D6_JOINTS; ++i) {
    tt[i] = s->th[i] + step[i];
  }
  d6_newton_t t;
  if (d6_newton_eval(p, g, tt, target, o, 0, &t) == D6_OK && t.merit < s->merit && t.conv) {
    for (int i = 0; i < D6_JOINTS; ++i) {
      s->th[i] = t.th[i];
    }
    for (int i = 0; i < 6; ++i) {
      s->pose[i] = t.pose[i];
    }
    s->inf = t.inf;
  }
}

/// Checks the arguments and options of d6_inverse_wrench into *o.
static d6_status_t d6_inverse_args(const d6_params_t *p, const double wrench_tcp[6],
                                   const double theta_guess_or_null[D6_JOINTS],
                                   const d6_solver_opts_t *opts_or_null, const double *theta_rad,
                                   d6_solver_opts_t *o) {
  if (d6_params_validate(p) != D6_OK || wrench_tcp == NULL || theta_rad == NULL) {
    return D6_ERR_PARAM;
  }
  if (opts_or_null != NULL) {
    *o = *opts_or_null;
  } else {
    d6_solver_opts_default(o);
  }
  if (o->max_iterations < 0 || !(o->tol_force_n > 0.0) || !(o->tol_moment_nm > 0.0) ||
      !isfinite(o->tol_force_n) || !isfinite(o->tol_moment_nm)) {
    return D6_ERR_PARAM;
  }
  if (!d6_finite(wrench_tcp, 6) ||
      (theta_guess_or_null != NULL && !d6_finite(theta_guess_or_null, D6_JOINTS))) {
    return D6_ERR_NONFINITE;
  }
  return D6_OK;
}

d6_status_t d6_inverse_wrench(const d6_params_t *p, const double wrench_tcp[6],
                              const double theta_guess_or_null[D6_JOINTS],
                              const d6_solver_opts_t *opts_or_null,
                              double theta_rad[D6_JOINTS], double pose_or_null[6],
                              d6_solver_info_t *info_or_null) {
  d6_solver_opts_t o;
  const d6_status_t bad = d6_inverse_args(p, wrench_tcp, theta_guess_or_null, opts_or_null, theta_rad, &o);
  if (bad != D6_OK) return bad;
  d6_geo_t g;
  d6_geo(p, &g);
  // Warm start from the guess; an unusable guess falls back to a cold start (θ = 0).
  static const double zero[D6_JOINTS] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  d6_newton_t s;
  if (theta_guess_or_null == NULL || d6_newton_eval(p, &g, theta_guess_or_null, wrench_tcp, &o, 1, &s) != D6_OK) {
    if (d6_newton_eval(p, &g, zero, wrench_tcp, &o, 1, &s) != D6_OK) {
      return D6_ERR_PARAM; // the neutral pose itself is not a valid configuration
    }
  }
  d6_status_t st = D6_ERR_NOT_CONVERGED;
  int it = 0;
  while (!s.conv && it < o.max_iterations) {
    const int k = d6_newton_iterate(p, &g, wrench_tcp, &o, &s);
    if (k < 0) {
      st = D6_ERR_SINGULAR;
      break;
    }
    ++it;
    if (k == 0) break; // no descent: stalled (reported as not converged)
  }
  if (s.conv && s.merit > 0.0) d6_newton_polish(p, &g, wrench_tcp, &o, &s);
  for (int i = 0; i < D6_JOINTS; ++i) {
    theta_rad[i] = s.th[i];
  }
  if (pose_or_null != NULL) {
    for (int i = 0; i < 6; ++i) {
      pose_or_null[i] = s.pose[i];
    }
  }
  if (info_or_null != NULL) {
    info_or_null->iterations = it;
    info_or_null->residual_norm = s.inf;
  }
  if (s.conv) {
    // The solution is accurate to ~1e-11 rad, so a wrench produced exactly at
    // the range boundary must not flip to out-of-range: allow D6_RANGE_SLACK_RAD.
    st = D6_OK;
    for (int i = 0; i < D6_JOINTS; ++i) {
      if (s.th[i] < p->theta_min_rad[i] - D6_RANGE_SLACK_RAD ||
          s.th[i] > p->theta_max_rad[i] + D6_RANGE_SLACK_RAD) {
        st = D6_ERR_OUT_OF_RANGE;
      }
    }
  }
  return st;
}
