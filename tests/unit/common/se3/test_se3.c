/// Unit tests of common/se3: XYZ Euler round trips, group properties of the
/// transforms, the Euler-rate Jacobian, and the ⊕ / ⊖ operators checked
/// against numerical differentiation of composed analytic trajectories.
/// Random samples come from a fixed-seed generator, so every run is the same.
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "se3/se3.h"
#include "d6_splitmix.h"

static const double PI = 3.14159265358979323846;

/* ---- helpers ---- */

/// splitmix64: small, fixed-seed, portable.
typedef struct {
  uint64_t s;
} rng_t;

static uint64_t rng_next(rng_t *r) { return d6_splitmix64(&r->s); }

/// Uniform in [lo, hi).
static double rng_uniform(rng_t *r, double lo, double hi) {
  return lo + (hi - lo) * ((double)(rng_next(r) >> 11) * (1.0 / 9007199254740992.0));
}

/// A pose with |x| < 1 m, φ, ψ ∈ (−π, π), ϑ within `margin` of neither ±π/2.
static void rand_pose(rng_t *r, double margin, double pose[6]) {
  for (int i = 0; i < 3; ++i) pose[i] = rng_uniform(r, -1.0, 1.0);
  pose[3] = rng_uniform(r, -PI, PI);
  pose[4] = rng_uniform(r, -PI / 2 + margin, PI / 2 - margin);
  pose[5] = rng_uniform(r, -PI, PI);
}

static void rand_state(rng_t *r, se3_state_t *s) {
  rand_pose(r, 0.0, s->pose);
  for (int i = 0; i < 6; ++i) {
    s->twist[i] = rng_uniform(r, -2.0, 2.0);
    s->accel[i] = rng_uniform(r, -5.0, 5.0);
  }
}

/// Angle difference wrapped to (−π, π].
static double ang_diff(double a, double b) {
  double d = fmod(a - b, 2.0 * PI);
  if (d > PI) d -= 2.0 * PI;
  if (d <= -PI) d += 2.0 * PI;
  return d;
}

static double tf_dist(const se3_tf_t *a, const se3_tf_t *b) {
  double m = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m = fmax(m, fabs(a->R[i][j] - b->R[i][j]));
    m = fmax(m, fabs(a->p_m[i] - b->p_m[i]));
  }
  return m;
}

/// Largest difference between two poses, compared as transforms (so that
/// angle wrapping and the gimbal-lock ambiguity do not matter).
static double pose_dist(const double a[6], const double b[6]) {
  se3_tf_t Ta, Tb;
  se3_tf_from_pose(a, &Ta);
  se3_tf_from_pose(b, &Tb);
  return tf_dist(&Ta, &Tb);
}

static double vec_dist(const double *a, const double *b, int n) {
  double m = 0.0;
  for (int i = 0; i < n; ++i) m = fmax(m, fabs(a[i] - b[i]));
  return m;
}

static double state_dist(const se3_state_t *a, const se3_state_t *b) {
  double m = pose_dist(a->pose, b->pose);
  m = fmax(m, vec_dist(a->twist, b->twist, 6));
  return fmax(m, vec_dist(a->accel, b->accel, 6));
}

/// ω from W = Ṙ·Rᵀ (skew-symmetric part).
static void vee_skew(const double W[3][3], double w[3]) {
  w[0] = 0.5 * (W[2][1] - W[1][2]);
  w[1] = 0.5 * (W[0][2] - W[2][0]);
  w[2] = 0.5 * (W[1][0] - W[0][1]);
}

static void mul_bt(const double A[3][3], const double B[3][3], double C[3][3]) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) C[i][j] = A[i][0] * B[j][0] + A[i][1] * B[j][1] + A[i][2] * B[j][2];
  }
}

/* ---- analytic trajectories ---- */

/// Pose coordinate k of a smooth trajectory: c0 + Σ amp·sin(f·t + ph), with
/// first and second derivatives. ϑ stays within ±(0.35 + 0.6) rad.
typedef struct {
  double c0[6], amp[6][2], f[6][2], ph[6][2];
} traj_t;

static void traj_rand(rng_t *r, traj_t *tr) {
  for (int k = 0; k < 6; ++k) {
    tr->c0[k] = (k == 4) ? rng_uniform(r, -0.35, 0.35) : rng_uniform(r, -1.0, 1.0);
    for (int j = 0; j < 2; ++j) {
      tr->amp[k][j] = (k == 4) ? rng_uniform(r, -0.3, 0.3) : rng_uniform(r, -0.8, 0.8);
      tr->f[k][j] = rng_uniform(r, 0.3, 3.0);
      tr->ph[k][j] = rng_uniform(r, -PI, PI);
    }
  }
}

static void traj_eval(const traj_t *tr, double t, double x[6], double xd[6], double xdd[6]) {
  for (int k = 0; k < 6; ++k) {
    x[k] = tr->c0[k];
    xd[k] = xdd[k] = 0.0;
    for (int j = 0; j < 2; ++j) {
      double a = tr->amp[k][j], f = tr->f[k][j], s = sin(f * t + tr->ph[k][j]),
             c = cos(f * t + tr->ph[k][j]);
      x[k] += a * s;
      xd[k] += a * f * c;
      xdd[k] -= a * f * f * s;
    }
  }
}

/// The frame state of an analytic trajectory at t: ω = J·rates,
/// α = J̇·rates + J·rates', with J̇ written out here (independent of se3.c).
static void traj_state(const traj_t *tr, double t, se3_state_t *s) {
  double x[6], xd[6], xdd[6];
  traj_eval(tr, t, x, xd, xdd);
  const double f = x[3], th = x[4], fd = xd[3], thd = xd[4];
  const double cf = cos(f), sf = sin(f), ct = cos(th), st = sin(th);
  const double J[3][3] = {{1, 0, st}, {0, cf, -sf * ct}, {0, sf, cf * ct}};
  const double Jd[3][3] = {{0, 0, ct * thd},
                           {0, -sf * fd, -cf * ct * fd + sf * st * thd},
                           {0, cf * fd, -sf * ct * fd - cf * st * thd}};
  memcpy(s->pose, x, sizeof x);
  for (int i = 0; i < 3; ++i) {
    s->twist[i] = xd[i];
    s->accel[i] = xdd[i];
    s->twist[3 + i] = s->accel[3 + i] = 0.0;
    for (int j = 0; j < 3; ++j) {
      s->twist[3 + i] += J[i][j] * xd[3 + j];
      s->accel[3 + i] += Jd[i][j] * xd[3 + j] + J[i][j] * xdd[3 + j];
    }
  }
}

/// Transform-valued function of time for finite differencing.
typedef void (*tf_of_t)(const void *ctx, double t, se3_tf_t *T);

/// Fourth-order central differences of T(t): twist and acceleration of the
/// moving frame in its parent (v = ṗ, a = p̈, ω = vee(Ṙ·Rᵀ), α = vee(R̈·Rᵀ),
/// the latter because Ṙ·Ṙᵀ is symmetric).
static void fd_state(tf_of_t fn, const void *ctx, double t, double h, se3_state_t *s) {
  se3_tf_t T[5];
  for (int k = 0; k < 5; ++k) fn(ctx, t + (k - 2) * h, &T[k]);
  const double c1[5] = {1.0 / 12, -8.0 / 12, 0, 8.0 / 12, -1.0 / 12};
  const double c2[5] = {-1.0 / 12, 16.0 / 12, -30.0 / 12, 16.0 / 12, -1.0 / 12};
  double Rd[3][3], Rdd[3][3], W[3][3];
  for (int i = 0; i < 3; ++i) {
    double pd = 0, pdd = 0;
    for (int k = 0; k < 5; ++k) {
      pd += c1[k] * T[k].p_m[i];
      pdd += c2[k] * T[k].p_m[i];
    }
    s->twist[i] = pd / h;
    s->accel[i] = pdd / (h * h);
    for (int j = 0; j < 3; ++j) {
      double d = 0, dd = 0;
      for (int k = 0; k < 5; ++k) {
        d += c1[k] * T[k].R[i][j];
        dd += c2[k] * T[k].R[i][j];
      }
      Rd[i][j] = d / h;
      Rdd[i][j] = dd / (h * h);
    }
  }
  mul_bt(Rd, T[2].R, W);
  vee_skew(W, &s->twist[3]);
  mul_bt(Rdd, T[2].R, W);
  vee_skew(W, &s->accel[3]);
  se3_pose_from_tf(&T[2], s->pose);
}

typedef struct {
  const traj_t *a, *b;
} pair_t;

static void traj_tf(const traj_t *tr, double t, se3_tf_t *T) {
  double x[6], xd[6], xdd[6];
  traj_eval(tr, t, x, xd, xdd);
  se3_tf_from_pose(x, T);
}

static void composed_tf(const void *ctx, double t, se3_tf_t *T) {
  const pair_t *p = ctx;
  se3_tf_t Ta, Tb;
  traj_tf(p->a, t, &Ta);
  traj_tf(p->b, t, &Tb);
  se3_tf_mul(&Ta, &Tb, T);
}

static void differenced_tf(const void *ctx, double t, se3_tf_t *T) {
  const pair_t *p = ctx;
  se3_tf_t Ta, Tb;
  traj_tf(p->a, t, &Ta);
  traj_tf(p->b, t, &Tb);
  se3_tf_inv(&Tb, &Tb);
  se3_tf_mul(&Ta, &Tb, T);
}

static void single_tf(const void *ctx, double t, se3_tf_t *T) { traj_tf(ctx, t, T); }

/* ---- tests: rotations and poses ---- */

static void test_rot_matches_product_of_axes(void **state) {
  (void)state;
  rng_t r = {11};
  for (int n = 0; n < 200; ++n) {
    double rpy[3] = {rng_uniform(&r, -PI, PI), rng_uniform(&r, -PI, PI), rng_uniform(&r, -PI, PI)};
    double R[3][3], Rx[3][3], Ry[3][3], Rz[3][3], zero[3] = {0, 0, 0}, e[3];
    memcpy(e, zero, sizeof e);
    e[0] = rpy[0];
    se3_rot_from_rpy(e, Rx);
    memcpy(e, zero, sizeof e);
    e[1] = rpy[1];
    se3_rot_from_rpy(e, Ry);
    memcpy(e, zero, sizeof e);
    e[2] = rpy[2];
    se3_rot_from_rpy(e, Rz);
    // The single-axis matrices are the textbook ones.
    assert_true(fabs(Rx[1][2] + sin(rpy[0])) < 1e-15 && fabs(Rx[0][0] - 1.0) < 1e-15);
    assert_true(fabs(Ry[0][2] - sin(rpy[1])) < 1e-15 && fabs(Ry[1][1] - 1.0) < 1e-15);
    assert_true(fabs(Rz[0][1] + sin(rpy[2])) < 1e-15 && fabs(Rz[2][2] - 1.0) < 1e-15);
    se3_tf_t A = {0}, B = {0}, C = {0}, P;
    memcpy(A.R, Rx, sizeof Rx);
    memcpy(B.R, Ry, sizeof Ry);
    memcpy(C.R, Rz, sizeof Rz);
    se3_tf_mul(&A, &B, &P);
    se3_tf_mul(&P, &C, &P);
    se3_rot_from_rpy(rpy, R);
    se3_tf_t Q = {0};
    memcpy(Q.R, R, sizeof R);
    assert_true(tf_dist(&P, &Q) < 1e-14);
    // Orthonormal with det +1.
    double det = R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
                 R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
                 R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
    assert_true(fabs(det - 1.0) < 1e-14);
  }
}

static void test_pose_round_trip_away_from_singularity(void **state) {
  (void)state;
  rng_t r = {12};
  for (int n = 0; n < 5000; ++n) {
    double x[6], y[6];
    rand_pose(&r, 1e-3, x);
    se3_tf_t T;
    se3_tf_from_pose(x, &T);
    se3_pose_from_tf(&T, y);
    for (int i = 0; i < 3; ++i) assert_true(y[i] == x[i]);
    // cond(ϑ ↦ decomposition) ~ 1/cos ϑ ≤ 1e3 here
    for (int i = 3; i < 6; ++i) assert_true(fabs(ang_diff(y[i], x[i])) < 1e-11);
    assert_true(y[4] >= -PI / 2 && y[4] <= PI / 2);
    assert_true(y[3] > -PI && y[3] <= PI && y[5] > -PI && y[5] <= PI);
  }
}

static void test_rot_round_trip_any_rotation(void **state) {
  (void)state;
  rng_t r = {13};
  // Any angles (ϑ outside [−π/2, π/2] too, ϑ exactly at and next to ±π/2):
  // vec_XYZ lands in the documented ranges and maps back to the same R.
  const double near[] = {0.0, 1e-15, 1e-13, 1e-11, 1e-9, 1e-7, 1e-4};
  for (int n = 0; n < 4000; ++n) {
    double rpy[3] = {rng_uniform(&r, -4.0, 4.0), rng_uniform(&r, -4.0, 4.0),
                     rng_uniform(&r, -4.0, 4.0)};
    if (n % 2) rpy[1] = ((n % 4) == 1 ? 1 : -1) * (PI / 2 - near[(n / 4) % 7]);
    double R[3][3], R2[3][3], out[3];
    se3_rot_from_rpy(rpy, R);
    se3_rpy_from_rot(R, out);
    assert_true(out[1] >= -PI / 2 && out[1] <= PI / 2);
    assert_true(out[0] > -PI && out[0] <= PI && out[2] > -PI && out[2] <= PI);
    se3_rot_from_rpy(out, R2);
    double m = 0.0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m = fmax(m, fabs(R[i][j] - R2[i][j]));
    // Inside the lock band (|cos ϑ| < 1e-12) dropping ψ costs up to 2·|cos ϑ|.
    const double ct = fabs(cos(rpy[1]));
    const double tol = 1e-14 + (ct < 1e-12 ? 2.0 * ct : 0.0);
    if (m >= tol) printf("n=%d rpy=%g %.17g %g err=%g\n", n, rpy[0], rpy[1], rpy[2], m);
    assert_true(m < tol);
  }
}

static void test_gimbal_lock_sets_psi_zero(void **state) {
  (void)state;
  rng_t r = {14};
  for (int n = 0; n < 500; ++n) {
    const double sgn = (n % 2) ? 1.0 : -1.0;
    double rpy[3] = {rng_uniform(&r, -PI, PI), sgn * PI / 2, rng_uniform(&r, -PI, PI)};
    double R[3][3], out[3];
    se3_rot_from_rpy(rpy, R);
    se3_rpy_from_rot(R, out);
    assert_true(out[2] == 0.0);
    assert_true(fabs(out[1] - sgn * PI / 2) < 1e-15);
    // Only φ + ψ (ϑ = +π/2) or φ − ψ (ϑ = −π/2) is defined; φ absorbs it.
    assert_true(fabs(ang_diff(out[0], rpy[0] + sgn * rpy[2])) < 1e-14);
  }
  // An exact lock built by hand (cos ϑ = 0 exactly).
  double R[3][3] = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}, out[3];
  se3_rpy_from_rot(R, out);
  assert_true(out[1] == PI / 2 && out[2] == 0.0 && fabs(out[0] - PI / 2) < 1e-15);
}

static void test_identity_and_known_values(void **state) {
  (void)state;
  se3_tf_t I, T;
  se3_tf_identity(&I);
  const double zero[6] = {0};
  se3_tf_from_pose(zero, &T);
  assert_true(tf_dist(&I, &T) == 0.0);
  // Rotation about x by +90°: y → z.
  const double X[6] = {1, 2, 3, PI / 2, 0, 0};
  const double y[3] = {0, 1, 0};
  double z[3];
  se3_tf_from_pose(X, &T);
  se3_tf_apply(&T, y, z);
  assert_true(fabs(z[0] - 1) < 1e-15 && fabs(z[1] - 2) < 1e-15 && fabs(z[2] - 4) < 1e-15);
  // Intrinsic order: first about x, then about the new y, then the new z.
  const double X2[6] = {0, 0, 0, PI / 2, PI / 2, 0};
  const double ex[3] = {1, 0, 0};
  se3_tf_from_pose(X2, &T);
  se3_tf_apply(&T, ex, z);  // Rx·Ry·e_x = Rx·(−e_z) = e_y
  assert_true(fabs(z[0]) < 1e-15 && fabs(z[1] - 1) < 1e-15 && fabs(z[2]) < 1e-15);
  se3_state_t s;
  se3_state_from_pose(X, &s);
  assert_true(memcmp(s.pose, X, sizeof X) == 0);
  for (int i = 0; i < 6; ++i) assert_true(s.twist[i] == 0.0 && s.accel[i] == 0.0);
}

/* ---- tests: group properties ---- */

static void test_group_properties_transforms(void **state) {
  (void)state;
  rng_t r = {21};
  se3_tf_t I;
  se3_tf_identity(&I);
  for (int n = 0; n < 2000; ++n) {
    double xa[6], xb[6], xc[6];
    rand_pose(&r, 0.0, xa);
    rand_pose(&r, 0.0, xb);
    rand_pose(&r, 0.0, xc);
    se3_tf_t A, B, C, L, R, Ai, P;
    se3_tf_from_pose(xa, &A);
    se3_tf_from_pose(xb, &B);
    se3_tf_from_pose(xc, &C);
    // identity
    se3_tf_mul(&A, &I, &P);
    assert_true(tf_dist(&P, &A) < 1e-15);
    se3_tf_mul(&I, &A, &P);
    assert_true(tf_dist(&P, &A) < 1e-15);
    // inverse, both sides, also in place
    se3_tf_inv(&A, &Ai);
    se3_tf_mul(&A, &Ai, &P);
    assert_true(tf_dist(&P, &I) < 1e-14);
    se3_tf_mul(&Ai, &A, &P);
    assert_true(tf_dist(&P, &I) < 1e-14);
    P = A;
    se3_tf_inv(&P, &P);
    assert_true(tf_dist(&P, &Ai) == 0.0);
    // associativity, with aliasing of out and an input
    se3_tf_mul(&A, &B, &L);
    se3_tf_mul(&L, &C, &L);
    se3_tf_mul(&B, &C, &R);
    se3_tf_mul(&A, &R, &R);
    assert_true(tf_dist(&L, &R) < 1e-14);
    // apply agrees with mul on the translation part
    double q[3], q2[3];
    se3_tf_apply(&A, B.p_m, q);
    se3_tf_mul(&A, &B, &P);
    assert_true(vec_dist(q, P.p_m, 3) < 1e-15);
    memcpy(q2, B.p_m, sizeof q2);
    se3_tf_apply(&A, q2, q2);
    assert_true(vec_dist(q, q2, 3) == 0.0);
  }
}

static void test_group_properties_poses(void **state) {
  (void)state;
  rng_t r = {22};
  const double zero[6] = {0};
  for (int n = 0; n < 2000; ++n) {
    double a[6], b[6], c[6], t1[6], t2[6], t3[6], ai[6];
    rand_pose(&r, 0.0, a);
    rand_pose(&r, 0.0, b);
    rand_pose(&r, 0.0, c);
    se3_pose_compose(a, zero, t1);
    assert_true(pose_dist(t1, a) < 1e-14);
    se3_pose_compose(zero, a, t1);
    assert_true(pose_dist(t1, a) < 1e-14);
    se3_pose_difference(zero, a, ai);  // T(a)⁻¹
    se3_pose_compose(a, ai, t1);
    assert_true(pose_dist(t1, zero) < 1e-14);
    se3_pose_compose(ai, a, t1);
    assert_true(pose_dist(t1, zero) < 1e-14);
    se3_pose_compose(a, b, t1);
    se3_pose_compose(t1, c, t1);
    se3_pose_compose(b, c, t2);
    se3_pose_compose(a, t2, t2);
    assert_true(pose_dist(t1, t2) < 1e-13);
    // difference undoes compose; between is a⁻¹·b
    se3_pose_compose(a, b, t1);
    se3_pose_difference(t1, b, t2);
    assert_true(pose_dist(t2, a) < 1e-13);
    se3_pose_between(a, t1, t3);
    assert_true(pose_dist(t3, b) < 1e-13);
  }
}

static void test_group_properties_states(void **state) {
  (void)state;
  rng_t r = {23};
  se3_state_t id;
  memset(&id, 0, sizeof id);
  for (int n = 0; n < 2000; ++n) {
    se3_state_t a, b, c, l, m, t;
    rand_state(&r, &a);
    rand_state(&r, &b);
    rand_state(&r, &c);
    // identity on both sides
    se3_compose(&a, &id, &t);
    assert_true(state_dist(&t, &a) < 1e-13);
    se3_compose(&id, &a, &t);
    assert_true(state_dist(&t, &a) < 1e-13);
    se3_difference(&a, &id, &t);
    assert_true(state_dist(&t, &a) < 1e-13);
    // inverse: (id ⊖ a) ⊕ a = id
    se3_state_t ai;
    se3_difference(&id, &a, &ai);
    se3_compose(&ai, &a, &t);
    assert_true(state_dist(&t, &id) < 1e-12);
    // associativity of the full kinematic transport
    se3_compose(&a, &b, &l);
    se3_compose(&l, &c, &l);
    se3_compose(&b, &c, &m);
    se3_compose(&a, &m, &m);
    assert_true(state_dist(&l, &m) < 1e-12);
    // ⊖ inverts ⊕ on the right: (a ⊕ b) ⊖ b = a, and (a ⊖ b) ⊕ b = a
    se3_compose(&a, &b, &t);
    se3_difference(&t, &b, &t);
    assert_true(state_dist(&t, &a) < 1e-12);
    se3_difference(&a, &b, &t);
    se3_compose(&t, &b, &t);
    assert_true(state_dist(&t, &a) < 1e-12);
    // aliasing of out with the second operand
    se3_state_t b2 = b;
    se3_compose(&a, &b, &t);
    se3_compose(&a, &b2, &b2);
    assert_true(memcmp(&t, &b2, sizeof t) == 0);
    b2 = b;
    se3_difference(&a, &b, &t);
    se3_difference(&a, &b2, &b2);
    assert_true(memcmp(&t, &b2, sizeof t) == 0);
  }
}

/* ---- tests: transport vs numerical differentiation ---- */

static void test_harness_state_matches_fd(void **state) {
  (void)state;
  // The analytic state of one trajectory agrees with finite differences of
  // its own pose, so the ⊕ / ⊖ checks below rest on a sound reference.
  rng_t r = {31};
  for (int n = 0; n < 50; ++n) {
    traj_t tr;
    traj_rand(&r, &tr);
    double t = rng_uniform(&r, 0.0, 5.0);
    se3_state_t s, f;
    traj_state(&tr, t, &s);
    fd_state(single_tf, &tr, t, 1e-3, &f);
    assert_true(vec_dist(s.twist, f.twist, 6) < 1e-7);
    assert_true(vec_dist(s.accel, f.accel, 6) < 1e-5);
  }
}

/// Applies a binary state operator (⊕ or ⊖) to two random analytic
/// trajectories at a random time and compares it with the finite-difference
/// state of `fd_tf`, the same operator applied to the poses alone.
typedef void (*state_op_t)(const se3_state_t *, const se3_state_t *, se3_state_t *);

static void check_op_matches_fd(const char *name, state_op_t op, tf_of_t fd_tf, uint64_t seed) {
  rng_t r = {seed};
  double worst_v = 0, worst_a = 0;
  for (int n = 0; n < 200; ++n) {
    traj_t ta, tb;
    traj_rand(&r, &ta);
    traj_rand(&r, &tb);
    pair_t p = {&ta, &tb};
    double t = rng_uniform(&r, 0.0, 5.0);
    se3_state_t a, b, c, f;
    traj_state(&ta, t, &a);
    traj_state(&tb, t, &b);
    op(&a, &b, &c);
    fd_state(fd_tf, &p, t, 1e-3, &f);
    assert_true(pose_dist(c.pose, f.pose) < 1e-14);
    worst_v = fmax(worst_v, vec_dist(c.twist, f.twist, 6));
    worst_a = fmax(worst_a, vec_dist(c.accel, f.accel, 6));
  }
  printf("%s vs FD: max |Δtwist| %.3g, max |Δaccel| %.3g\n", name, worst_v, worst_a);
  assert_true(worst_v < 1e-7);
  assert_true(worst_a < 1e-5);
}

static void test_compose_matches_fd(void **state) {
  (void)state;
  check_op_matches_fd("compose", se3_compose, composed_tf, 32);
}

static void test_difference_matches_fd(void **state) {
  (void)state;
  check_op_matches_fd("difference", se3_difference, differenced_tf, 33);
}

static void test_transport_terms_individually(void **state) {
  (void)state;
  // Hand-checkable cases of each transport term of ⊕.
  se3_state_t a, b, c;
  memset(&a, 0, sizeof a);
  memset(&b, 0, sizeof b);
  b.pose[0] = 2.0;     // B at 2 m along A's x
  a.twist[5] = 3.0;    // A spins at 3 rad/s about z
  se3_compose(&a, &b, &c);
  assert_true(fabs(c.twist[1] - 6.0) < 1e-15);      // ω × r
  assert_true(fabs(c.accel[0] + 18.0) < 1e-14);     // centripetal −ω²r
  b.twist[1] = 1.0;  // B slides along A's y at 1 m/s
  se3_compose(&a, &b, &c);
  assert_true(fabs(c.accel[0] + 18.0 + 6.0) < 1e-14);  // + Coriolis 2ω × v = −6 x̂
  memset(&b.twist, 0, sizeof b.twist);
  a.twist[5] = 0.0;
  a.accel[5] = 4.0;  // angular acceleration of A
  se3_compose(&a, &b, &c);
  assert_true(fabs(c.accel[1] - 8.0) < 1e-15);  // α × r
  a.accel[5] = 0.0;
  a.twist[5] = 3.0;
  b.twist[3] = 2.0;  // B spins about A's x while A spins about z
  se3_compose(&a, &b, &c);
  assert_true(fabs(c.accel[4] - 6.0) < 1e-15);  // ω_a × ω_b' = 3ẑ × 2x̂ = 6ŷ
}

/* ---- tests: Euler-rate Jacobian ---- */

static void test_jacobian_matches_fd(void **state) {
  (void)state;
  rng_t r = {41};
  for (int n = 0; n < 500; ++n) {
    double rpy[3] = {rng_uniform(&r, -PI, PI), rng_uniform(&r, -1.5, 1.5),
                     rng_uniform(&r, -PI, PI)};
    double rates[3] = {rng_uniform(&r, -2, 2), rng_uniform(&r, -2, 2), rng_uniform(&r, -2, 2)};
    // ω_num = vee(Ṙ·Rᵀ) along rpy(t) = rpy + t·rates
    const double h = 1e-4;
    double Rm[3][3], Rp[3][3], R0[3][3], Rd[3][3], W[3][3], e[3], w_num[3];
    for (int i = 0; i < 3; ++i) e[i] = rpy[i] - h * rates[i];
    se3_rot_from_rpy(e, Rm);
    for (int i = 0; i < 3; ++i) e[i] = rpy[i] + h * rates[i];
    se3_rot_from_rpy(e, Rp);
    se3_rot_from_rpy(rpy, R0);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Rd[i][j] = (Rp[i][j] - Rm[i][j]) / (2 * h);
    mul_bt(Rd, R0, W);
    vee_skew(W, w_num);
    double J[3][3], w[3];
    se3_euler_rate_jacobian(rpy, J);
    for (int i = 0; i < 3; ++i) w[i] = J[i][0] * rates[0] + J[i][1] * rates[1] + J[i][2] * rates[2];
    assert_true(vec_dist(w, w_num, 3) < 1e-7);
    // det J = cos ϑ
    double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) +
                 J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
    assert_true(fabs(det - cos(rpy[1])) < 1e-14);
    // the inverse is the inverse, and the rates come back
    double Ji[3][3], back[3];
    assert_int_equal(se3_euler_rate_jacobian_inv(rpy, SE3_GIMBAL_MIN_COS, Ji), SE3_OK);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        double s = J[i][0] * Ji[0][j] + J[i][1] * Ji[1][j] + J[i][2] * Ji[2][j];
        assert_true(fabs(s - (i == j)) < 1e-12);
      }
    }
    assert_int_equal(se3_euler_rates_from_omega(rpy, w, SE3_GIMBAL_MIN_COS, back), SE3_OK);
    assert_true(vec_dist(back, rates, 3) < 1e-12);
  }
}

static void test_jacobian_inverse_singular(void **state) {
  (void)state;
  const double sentinel = 12345.0;
  double Ji[3][3], rates[3] = {sentinel, sentinel, sentinel};
  const double w[3] = {0.1, 0.2, 0.3};
  const double ths[] = {PI / 2, -PI / 2, PI / 2 - 1e-7, -PI / 2 + 5e-7, 3 * PI / 2};
  for (size_t k = 0; k < sizeof ths / sizeof ths[0]; ++k) {
    const double rpy[3] = {0.3, ths[k], -0.2};
    for (int i = 0; i < 9; ++i) (&Ji[0][0])[i] = sentinel;
    assert_int_equal(se3_euler_rate_jacobian_inv(rpy, SE3_GIMBAL_MIN_COS, Ji), SE3_ERR_SINGULAR);
    for (int i = 0; i < 9; ++i) assert_true((&Ji[0][0])[i] == sentinel);
    assert_int_equal(se3_euler_rates_from_omega(rpy, w, SE3_GIMBAL_MIN_COS, rates),
                     SE3_ERR_SINGULAR);
    for (int i = 0; i < 3; ++i) assert_true(rates[i] == sentinel);
    // J itself stays defined at the singularity.
    double J[3][3];
    se3_euler_rate_jacobian(rpy, J);
    assert_true(se3_all_finite(&J[0][0], 9));
  }
  // The threshold is the caller's: just inside it is refused, just outside it is finite.
  const double rpy[3] = {0.3, acos(1e-4), -0.2};
  assert_int_equal(se3_euler_rate_jacobian_inv(rpy, 2e-4, Ji), SE3_ERR_SINGULAR);
  assert_int_equal(se3_euler_rate_jacobian_inv(rpy, 5e-5, Ji), SE3_OK);
  assert_true(se3_all_finite(&Ji[0][0], 9));
  // A threshold of zero still never divides by zero.
  const double lock[3] = {0.0, PI / 2, 0.0};
  assert_int_equal(se3_euler_rates_from_omega(lock, w, 0.0, rates), SE3_OK);  // cos(π/2) ≈ 6e-17
  assert_true(se3_all_finite(rates, 3));
}

/* ---- tests: non-finite input ---- */

static void test_nonfinite_inputs(void **state) {
  (void)state;
  const double sentinel = -777.0;
  const double bad[] = {NAN, INFINITY, -INFINITY};
  double Ji[3][3], rates[3];
  for (size_t k = 0; k < 3; ++k) {
    for (int pos = 0; pos < 3; ++pos) {
      double rpy[3] = {0.1, 0.2, 0.3}, w[3] = {1, 2, 3};
      for (int i = 0; i < 9; ++i) (&Ji[0][0])[i] = sentinel;
      for (int i = 0; i < 3; ++i) rates[i] = sentinel;
      rpy[pos] = bad[k];
      assert_int_equal(se3_euler_rate_jacobian_inv(rpy, SE3_GIMBAL_MIN_COS, Ji), SE3_ERR_NONFINITE);
      assert_int_equal(se3_euler_rates_from_omega(rpy, w, SE3_GIMBAL_MIN_COS, rates),
                       SE3_ERR_NONFINITE);
      rpy[pos] = 0.2;
      w[pos] = bad[k];
      assert_int_equal(se3_euler_rates_from_omega(rpy, w, SE3_GIMBAL_MIN_COS, rates),
                       SE3_ERR_NONFINITE);
      for (int i = 0; i < 9; ++i) assert_true((&Ji[0][0])[i] == sentinel);
      for (int i = 0; i < 3; ++i) assert_true(rates[i] == sentinel);
    }
  }
  const double rpy[3] = {0.1, 0.2, 0.3};
  assert_int_equal(se3_euler_rate_jacobian_inv(rpy, NAN, Ji), SE3_ERR_NONFINITE);
  // Finite inputs whose rates overflow are refused, not returned as inf.
  const double huge[3] = {1e308, 1e308, 1e308}, steep[3] = {0.7, 1.5707963, 0.0};
  for (int i = 0; i < 3; ++i) rates[i] = sentinel;
  assert_int_equal(se3_euler_rates_from_omega(steep, huge, 1e-12, rates), SE3_ERR_NONFINITE);
  for (int i = 0; i < 3; ++i) assert_true(rates[i] == sentinel);

  // se3_all_finite
  const double ok[4] = {0, -1e308, 1e-320, 5};
  assert_int_equal(se3_all_finite(ok, 4), 1);
  assert_int_equal(se3_all_finite(ok, 0), 1);
  assert_int_equal(se3_all_finite(NULL, 0), 1);
  assert_int_equal(se3_all_finite(NULL, 3), 0);
  for (size_t k = 0; k < 3; ++k) {
    double v[4] = {0, 1, 2, 3};
    v[3] = bad[k];
    assert_int_equal(se3_all_finite(v, 4), 0);
    assert_int_equal(se3_all_finite(v, 3), 1);
  }

  // Non-finite values propagate: nothing comes back finite-looking.
  for (size_t k = 0; k < 3; ++k) {
    for (int i = 0; i < 9; ++i) {
      double R[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, out[3];
      (&R[0][0])[i] = bad[k];
      se3_rpy_from_rot(R, out);
      for (int j = 0; j < 3; ++j) assert_true(isnan(out[j]));
    }
    for (int i = 0; i < 18; ++i) {
      se3_state_t a, b, c;
      memset(&a, 0, sizeof a);
      memset(&b, 0, sizeof b);
      a.twist[5] = 1.0;  // so that b's pose reaches the twist too
      (&b.pose[0])[i] = bad[k];
      se3_compose(&a, &b, &c);
      assert_false(se3_all_finite(&c.pose[0], 18));
      se3_difference(&b, &a, &c);
      assert_false(se3_all_finite(&c.pose[0], 18));
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rot_matches_product_of_axes),
      cmocka_unit_test(test_pose_round_trip_away_from_singularity),
      cmocka_unit_test(test_rot_round_trip_any_rotation),
      cmocka_unit_test(test_gimbal_lock_sets_psi_zero),
      cmocka_unit_test(test_identity_and_known_values),
      cmocka_unit_test(test_group_properties_transforms),
      cmocka_unit_test(test_group_properties_poses),
      cmocka_unit_test(test_group_properties_states),
      cmocka_unit_test(test_harness_state_matches_fd),
      cmocka_unit_test(test_compose_matches_fd),
      cmocka_unit_test(test_difference_matches_fd),
      cmocka_unit_test(test_transport_terms_individually),
      cmocka_unit_test(test_jacobian_matches_fd),
      cmocka_unit_test(test_jacobian_inverse_singular),
      cmocka_unit_test(test_nonfinite_inputs),
  };
  return cmocka_run_group_tests_name("se3", tests, NULL, NULL);
}
