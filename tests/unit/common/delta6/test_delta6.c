/// Unit tests of common/delta6: properties over seeded random samples of the
/// joint range and its corners, for both spring variants.
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "delta6/delta6.h"
#include "se3/se3.h"
#include "d6_splitmix.h"

#define NVAR 2
#define PI 3.14159265358979323846
static const d6_variant_t variants[NVAR] = {D6_VARIANT_ORIGINAL,
                                            D6_VARIANT_DOUBLE_SPRINGS_ROLL_PITCH};

/* splitmix64: fixed seeds, reproducible samples */
static double rnd(uint64_t *s) { return d6_splitmix_unit(s); }
static double uni(uint64_t *s, double lo, double hi) { return lo + (hi - lo) * rnd(s); }

static void params_for(int v, d6_params_t *p) {
  d6_params_default(p);
  p->variant = variants[v];
}

static void random_theta(uint64_t *s, double scale, double th[6]) {
  for (int i = 0; i < 6; ++i) {
    th[i] = uni(s, -scale, scale) * D6_THETA_LIMIT_RAD;
  }
}

/// Sample k of the 3^6 grid {−L, 0, +L}^6 (corners, edges, face centres).
static void grid_theta(int k, double th[6]) {
  for (int i = 0; i < 6; ++i) {
    th[i] = (double)(k % 3 - 1) * D6_THETA_LIMIT_RAD;
    k /= 3;
  }
}
#define NGRID 729

static double maxabs_diff(const double *a, const double *b, int n) {
  double m = 0.0;
  for (int i = 0; i < n; ++i) {
    const double d = fabs(a[i] - b[i]);
    if (d > m || isnan(d)) {
      m = isnan(d) ? INFINITY : d;
    }
  }
  return m;
}

/* --- parameters and small helpers ---------------------------------------- */

static void test_defaults(void **state) {
  (void)state;
  d6_params_t p;
  d6_params_default(&p);
  assert_int_equal(d6_params_validate(&p), D6_OK);
  assert_true(p.rf_mm == 40.0 && p.re_mm == 120.0 && p.f_mm == 72.0 && p.e_mm == 21.24);
  assert_true(p.z_offset_mm == 63.0 && p.k_s_nm_per_rad == 0.639236);
  assert_true(fabs(p.theta_offset_rad - PI / 6.0) < 1e-15);
  const int8_t sign[6] = {1, 1, 1, -1, -1, -1};
  assert_memory_equal(p.joint_sign, sign, sizeof sign);
  for (int i = 0; i < 6; ++i) {
    assert_true(p.theta_min_rad[i] == -D6_THETA_LIMIT_RAD);
    assert_true(p.theta_max_rad[i] == D6_THETA_LIMIT_RAD);
    assert_true(d6_joint_stiffness(&p, i) == 0.639236);
  }
  p.variant = D6_VARIANT_DOUBLE_SPRINGS_ROLL_PITCH;
  for (int i = 0; i < 6; ++i) {
    assert_true(d6_joint_stiffness(&p, i) == ((i == 3 || i == 4) ? 2.0 : 1.0) * 0.639236);
  }
  // Neutral pose: TCP at (0, 0, 0.167301 m), no rotation, zero wrench.
  d6_params_default(&p);
  const double z[6] = {0};
  double pose[6], w[6];
  assert_int_equal(d6_fk(&p, z, pose), D6_OK);
  assert_true(fabs(pose[0]) < 1e-15 && fabs(pose[1]) < 1e-15);
  assert_true(fabs(pose[2] - 0.167301) < 5e-7);
  assert_true(fabs(pose[3]) + fabs(pose[4]) + fabs(pose[5]) == 0.0);
  assert_int_equal(d6_wrench(&p, z, w, NULL), D6_OK);
  for (int i = 0; i < 6; ++i) {
    assert_true(w[i] == 0.0);
  }
}

static void test_names_and_validation(void **state) {
  (void)state;
  d6_variant_t v = D6_VARIANT_ORIGINAL;
  assert_int_equal(d6_variant_from_name("double-springs-roll-pitch", &v), D6_OK);
  assert_int_equal(v, D6_VARIANT_DOUBLE_SPRINGS_ROLL_PITCH);
  assert_int_equal(d6_variant_from_name("original", &v), D6_OK);
  assert_int_equal(v, D6_VARIANT_ORIGINAL);
  assert_int_equal(d6_variant_from_name("Original", &v), D6_ERR_PARAM);
  assert_int_equal(d6_variant_from_name("", &v), D6_ERR_PARAM);
  assert_int_equal(d6_variant_from_name(NULL, &v), D6_ERR_PARAM);
  assert_string_equal(d6_variant_name(D6_VARIANT_DOUBLE_SPRINGS_ROLL_PITCH),
                      "double-springs-roll-pitch");
  assert_string_equal(d6_status_str(D6_ERR_UNREACHABLE), "unreachable");
  assert_string_equal(d6_status_str((d6_status_t)99), "unknown");

  d6_params_t p, q;
  d6_params_default(&p);
  const double th[6] = {0};
  double out[6];
  assert_int_equal(d6_params_validate(NULL), D6_ERR_PARAM);
  q = p; q.re_mm = NAN;            assert_int_equal(d6_params_validate(&q), D6_ERR_PARAM);
  q = p; q.rf_mm = -1.0;           assert_int_equal(d6_params_validate(&q), D6_ERR_PARAM);
  q = p; q.k_s_nm_per_rad = 0.0;   assert_int_equal(d6_params_validate(&q), D6_ERR_PARAM);
  q = p; q.e_mm = 80.0;            assert_int_equal(d6_params_validate(&q), D6_ERR_PARAM);
  q = p; q.variant = (d6_variant_t)7; assert_int_equal(d6_params_validate(&q), D6_ERR_PARAM);
  q = p; q.joint_sign[2] = 0;      assert_int_equal(d6_params_validate(&q), D6_ERR_PARAM);
  q = p; q.theta_min_rad[1] = 1.0; assert_int_equal(d6_params_validate(&q), D6_ERR_PARAM);
  q = p; q.theta_max_rad[5] = INFINITY; assert_int_equal(d6_params_validate(&q), D6_ERR_PARAM);
  q = p; q.re_mm = NAN;
  assert_int_equal(d6_fk(&q, th, out), D6_ERR_PARAM);
  assert_int_equal(d6_ik(&q, th, out), D6_ERR_PARAM);
  assert_int_equal(d6_wrench(&q, th, out, NULL), D6_ERR_PARAM);
  assert_int_equal(d6_inverse_wrench(&q, th, NULL, NULL, out, NULL, NULL), D6_ERR_PARAM);
  assert_int_equal(d6_fk(&p, NULL, out), D6_ERR_PARAM);
  d6_solver_opts_t o;
  d6_solver_opts_default(&o);
  assert_int_equal(o.max_iterations, 20);
  o.tol_force_n = 0.0;
  assert_int_equal(d6_inverse_wrench(&p, th, NULL, &o, out, NULL, NULL), D6_ERR_PARAM);
}

static void test_counts(void **state) {
  (void)state;
  d6_params_t p;
  d6_params_default(&p);
  const int32_t c[6] = {16383, -16383, 4096, 1000, -2000, 0};
  double th[6];
  d6_theta_from_counts(&p, c, th);
  assert_true(fabs(th[0] - 2.0 * PI) < 1e-15);
  assert_true(fabs(th[1] + 2.0 * PI) < 1e-15);
  assert_true(fabs(th[2] - 4096.0 / 16383.0 * 2.0 * PI) < 1e-15);
  assert_true(fabs(th[3] + 1000.0 / 16383.0 * 2.0 * PI) < 1e-15); // sign −1
  assert_true(fabs(th[4] - 2000.0 / 16383.0 * 2.0 * PI) < 1e-15);
  assert_true(th[5] == 0.0);
}

static void test_check_range(void **state) {
  (void)state;
  d6_params_t p;
  d6_params_default(&p);
  double th[6] = {0.6, -0.6, 0, 0, 0, 0};
  assert_int_equal(d6_check_range(&p, th), D6_OK);
  th[2] = 0.6000001;
  assert_int_equal(d6_check_range(&p, th), D6_ERR_OUT_OF_RANGE);
  th[2] = NAN;
  assert_int_equal(d6_check_range(&p, th), D6_ERR_NONFINITE);
}

/* --- kinematics ------------------------------------------------------------ */

/// FK then IK returns θ, over random θ in the range and the 3^6 grid.
static void test_fk_ik_roundtrip(void **state) {
  (void)state;
  uint64_t seed = 1;
  for (int v = 0; v < NVAR; ++v) {
    d6_params_t p;
    params_for(v, &p);
    double worst = 0.0;
    for (int n = 0; n < 20000 + NGRID; ++n) {
      double th[6], pose[6], back[6];
      if (n < NGRID) {
        grid_theta(n, th);
      } else {
        random_theta(&seed, 1.0, th);
      }
      assert_int_equal(d6_fk(&p, th, pose), D6_OK);
      assert_int_equal(d6_ik(&p, pose, back), D6_OK);
      const double d = maxabs_diff(th, back, 6);
      worst = d > worst ? d : worst;
    }
    print_message("fk-ik round trip (%s): max |dtheta| = %.3g rad\n", d6_variant_name(p.variant),
                  worst);
    assert_true(worst < 1e-12);
  }
}

/// IK then FK returns the pose, over a box enclosing the reachable workspace
/// (poses IK rejects are skipped; enough must be reachable).
static void test_ik_fk_roundtrip(void **state) {
  (void)state;
  uint64_t seed = 2;
  d6_params_t p;
  d6_params_default(&p);
  int reachable = 0, in_range = 0;
  double worst = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const double pose[6] = {uni(&seed, -0.06, 0.06),  uni(&seed, -0.06, 0.06),
                            uni(&seed, 0.12, 0.215),  uni(&seed, -0.7, 0.7),
                            uni(&seed, -0.7, 0.7),    uni(&seed, -0.7, 0.7)};
    double th[6], back[6];
    const d6_status_t s = d6_ik(&p, pose, th);
    if (s == D6_ERR_UNREACHABLE) {
      continue;
    }
    assert_int_equal(s, D6_OK);
    ++reachable;
    in_range += d6_check_range(&p, th) == D6_OK;
    assert_int_equal(d6_fk(&p, th, back), D6_OK);
    const double d = maxabs_diff(pose, back, 6);
    worst = d > worst ? d : worst;
  }
  print_message("ik-fk round trip: %d reachable (%d in range) of 20000, max |dpose| = %.3g\n",
                reachable, in_range, worst);
  assert_true(reachable > 5000 && in_range > 500);
  assert_true(worst < 1e-12);
}

static void test_unreachable_and_nonfinite(void **state) {
  (void)state;
  d6_params_t p;
  d6_params_default(&p);
  double out[6];
  const double far[6] = {0.0, 0.0, 0.40, 0, 0, 0};     // rods too short
  const double wide[6] = {0.12, 0.0, 0.167, 0, 0, 0};  // leg 1 cannot reach
  const double nan_pose[6] = {0.0, 0.0, NAN, 0, 0, 0};
  const double inf_th[6] = {0, 0, 0, 0, INFINITY, 0};
  memset(out, 0, sizeof out);
  assert_int_equal(d6_ik(&p, far, out), D6_ERR_UNREACHABLE);
  assert_int_equal(d6_ik(&p, wide, out), D6_ERR_UNREACHABLE);
  assert_int_equal(d6_ik(&p, nan_pose, out), D6_ERR_NONFINITE);
  assert_int_equal(d6_fk(&p, inf_th, out), D6_ERR_NONFINITE);
  assert_int_equal(d6_wrench(&p, inf_th, out, NULL), D6_ERR_NONFINITE);
  assert_int_equal(d6_wrench_from_torque(&p, inf_th, out), D6_ERR_NONFINITE);
  double J[6][6];
  assert_int_equal(d6_jacobian(&p, inf_th, J), D6_ERR_NONFINITE);
  assert_int_equal(d6_wrench_jacobian(&p, inf_th, J), D6_ERR_NONFINITE);
  assert_int_equal(d6_ik_jacobian(&p, inf_th, J), D6_ERR_NONFINITE);
  // Finite but absurd inputs give a status, never NaN outputs.
  const double huge_th[6] = {1e308, 0, 0, 0, 0, 0};
  const double huge_pose[6] = {1e200, 0, 0.1, 0, 0, 0};
  const double huge_z[6] = {0, 0, 1e200, 0, 0, 0};
  assert_int_equal(d6_wrench(&p, huge_th, out, NULL), D6_ERR_NONFINITE);
  assert_int_equal(d6_ik(&p, huge_pose, out), D6_ERR_UNREACHABLE);
  assert_int_equal(d6_ik(&p, huge_z, out), D6_ERR_UNREACHABLE);
  // Rods shorter than the elbow circle: the three spheres do not meet.
  d6_params_t q = p;
  q.re_mm = 50.0;
  const double zero[6] = {0};
  assert_int_equal(d6_fk(&q, zero, out), D6_ERR_UNREACHABLE);
  assert_int_equal(d6_wrench(&q, zero, out, NULL), D6_ERR_UNREACHABLE);
}

/// d6_neutral_pose is FK at θ = 0 for any valid geometry (random, fixed seed),
/// and refuses what d6_fk refuses without writing the pose.
static void test_neutral_pose(void **state) {
  (void)state;
  d6_params_t p;
  d6_params_default(&p);
  const double zero[6] = {0};
  double n[6], f[6];
  assert_int_equal(d6_neutral_pose(&p, n), D6_OK);
  assert_int_equal(d6_fk(&p, zero, f), D6_OK);
  assert_memory_equal(n, f, sizeof n);
  uint64_t rng = 0x6e657574ULL;
  for (int k = 0; k < 200; ++k) {
    d6_params_t q = p;
    q.f_mm *= 0.8 + 0.4 * rnd(&rng);
    q.re_mm *= 0.8 + 0.4 * rnd(&rng);
    q.rf_mm *= 0.8 + 0.4 * rnd(&rng);
    const d6_status_t sf = d6_fk(&q, zero, f);
    for (int i = 0; i < 6; ++i) n[i] = -7.0;
    const d6_status_t sn = d6_neutral_pose(&q, n);
    assert_int_equal(sn, sf);
    if (sn == D6_OK) {
      assert_memory_equal(n, f, sizeof n);
    } else {
      for (int i = 0; i < 6; ++i) assert_true(n[i] == -7.0);
    }
  }
  d6_params_t bad = p;
  bad.re_mm = 50.0;  // the spheres do not meet
  for (int i = 0; i < 6; ++i) n[i] = -7.0;
  assert_int_equal(d6_neutral_pose(&bad, n), D6_ERR_UNREACHABLE);
  assert_true(n[0] == -7.0 && n[5] == -7.0);
  assert_int_equal(d6_neutral_pose(&p, NULL), D6_ERR_PARAM);
  assert_int_equal(d6_neutral_pose(NULL, n), D6_ERR_PARAM);
}

/// Central finite differences of f at x (h per column), n outputs.
typedef d6_status_t (*vecfn)(const d6_params_t *p, const double x[6], double y[6]);
static d6_status_t wrench_fn(const d6_params_t *p, const double x[6], double y[6]) {
  return d6_wrench(p, x, y, NULL);
}
static void fd_jacobian(vecfn f, const d6_params_t *p, const double x[6], double h,
                        double J[6][6]) {
  for (int j = 0; j < 6; ++j) {
    double xp[6], xm[6], yp[6], ym[6];
    memcpy(xp, x, sizeof xp);
    memcpy(xm, x, sizeof xm);
    xp[j] += h;
    xm[j] -= h;
    assert_int_equal(f(p, xp, yp), D6_OK);
    assert_int_equal(f(p, xm, ym), D6_OK);
    for (int i = 0; i < 6; ++i) {
      J[i][j] = (yp[i] - ym[i]) / (2.0 * h);
    }
  }
}

static void check_jacobian(vecfn f, d6_status_t (*jac)(const d6_params_t *, const double *,
                                                       double (*)[6]),
                           const char *name, double h, double tol) {
  uint64_t seed = 3;
  for (int v = 0; v < NVAR; ++v) {
    d6_params_t p;
    params_for(v, &p);
    double worst = 0.0;
    for (int n = 0; n < 300; ++n) {
      double th[6], J[6][6], Jfd[6][6];
      if (n < 64) {
        grid_theta(n * 11, th);
      } else {
        random_theta(&seed, 1.0, th);
      }
      assert_int_equal(jac(&p, th, J), D6_OK);
      fd_jacobian(f, &p, th, h, Jfd);
      double scale = 1.0;
      for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
          scale = fmax(scale, fabs(Jfd[i][j]));
        }
      }
      for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
          worst = fmax(worst, fabs(J[i][j] - Jfd[i][j]) / scale);
        }
      }
    }
    print_message("%s vs finite differences (%s): max rel err %.3g\n", name,
                  d6_variant_name(p.variant), worst);
    assert_true(worst < tol);
  }
}

static void test_jacobian_fd(void **state) {
  (void)state;
  check_jacobian(d6_fk, d6_jacobian, "d6_jacobian", 1e-6, 1e-8);
}

static void test_wrench_jacobian_fd(void **state) {
  (void)state;
  check_jacobian(wrench_fn, d6_wrench_jacobian, "d6_wrench_jacobian", 1e-6, 1e-8);
}

/// The force part is the virtual-work map: F (base frame) = J_ikᵀ·τ1..3 with
/// J_ik = ∂θ/∂x from finite differences of the IK, and F_T = Rᵀ·F.
static void test_force_is_virtual_work(void **state) {
  (void)state;
  uint64_t seed = 4;
  for (int v = 0; v < NVAR; ++v) {
    d6_params_t p;
    params_for(v, &p);
    double worst = 0.0, worst_an = 0.0;
    for (int n = 0; n < 500; ++n) {
      double th[6], pose[6], w[6], Jik[6][6], Jan[6][6];
      random_theta(&seed, 1.0, th);
      assert_int_equal(d6_wrench(&p, th, w, pose), D6_OK);
      fd_jacobian(d6_ik, &p, pose, 1e-7, Jik);
      assert_int_equal(d6_ik_jacobian(&p, th, Jan), D6_OK);
      for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) {
          worst_an = fmax(worst_an, fabs(Jan[i][j] - Jik[i][j]) / 100.0);
        }
      }
      double F[3] = {0, 0, 0};
      for (int r = 0; r < 3; ++r) {
        for (int i = 0; i < 3; ++i) {
          F[r] += Jik[i][r] * d6_joint_stiffness(&p, i) * th[i];
        }
      }
      // Rotate into the TCP frame: R = Rz(θ6)·Rx(θ4)·Ry(θ5) as rotations.
      double R[3][3];
      {
        const double sb = sin(th[3]), cb = cos(th[3]), sc = sin(th[4]), cc = cos(th[4]);
        const double sa = sin(th[5]), ca = cos(th[5]);
        const double Rz[3][3] = {{ca, -sa, 0}, {sa, ca, 0}, {0, 0, 1}};
        const double Rx[3][3] = {{1, 0, 0}, {0, cb, -sb}, {0, sb, cb}};
        const double Ry[3][3] = {{cc, 0, sc}, {0, 1, 0}, {-sc, 0, cc}};
        double T[3][3];
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) {
            T[i][j] = 0;
            for (int k = 0; k < 3; ++k) T[i][j] += Rz[i][k] * Rx[k][j];
          }
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) {
            R[i][j] = 0;
            for (int k = 0; k < 3; ++k) R[i][j] += T[i][k] * Ry[k][j];
          }
      }
      for (int r = 0; r < 3; ++r) {
        const double ft = R[0][r] * F[0] + R[1][r] * F[1] + R[2][r] * F[2];
        worst = fmax(worst, fabs(ft - w[r]));
      }
    }
    print_message("F = J_ik^T tau (%s): max |dF| = %.3g N, |J_ik analytic - fd|/100 = %.3g\n",
                  d6_variant_name(p.variant), worst, worst_an);
    assert_true(worst < 1e-6);
    assert_true(worst_an < 1e-6);
  }
}

/// The moment part is (τ4, τ5, τ6) rotated: |M_T| = |(k4θ4, k5θ5, k6θ6)|, and
/// d6_wrench_from_torque(k·θ) = d6_wrench(θ).
static void test_moment_and_torque_form(void **state) {
  (void)state;
  uint64_t seed = 5;
  for (int v = 0; v < NVAR; ++v) {
    d6_params_t p;
    params_for(v, &p);
    for (int n = 0; n < 500; ++n) {
      double th[6], tau[6], w1[6], w2[6];
      random_theta(&seed, 1.0, th);
      for (int i = 0; i < 6; ++i) {
        tau[i] = d6_joint_stiffness(&p, i) * th[i];
      }
      assert_int_equal(d6_wrench(&p, th, w1, NULL), D6_OK);
      assert_int_equal(d6_wrench_from_torque(&p, tau, w2), D6_OK);
      assert_true(maxabs_diff(w1, w2, 6) < 1e-12);
      const double m1 = sqrt(w1[3] * w1[3] + w1[4] * w1[4] + w1[5] * w1[5]);
      const double m0 = sqrt(tau[3] * tau[3] + tau[4] * tau[4] + tau[5] * tau[5]);
      assert_true(fabs(m1 - m0) < 1e-14);
    }
  }
}

/// out = a·b (3×3).
static void mat3_mul(const double a[3][3], const double b[3][3], double out[3][3]) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      out[i][j] = 0;
      for (int k = 0; k < 3; ++k) out[i][j] += a[i][k] * b[k][j];
    }
}

/// The FK orientation is the rotation Rz(θ6)·Rx(θ4)·Ry(θ5), in the XYZ
/// convention of se3.h (se3_rot_from_rpy / se3_rpy_from_rot agree with it).
static void test_orientation_matches_se3(void **state) {
  (void)state;
  uint64_t seed = 7;
  d6_params_t p;
  d6_params_default(&p);
  double worst = 0.0;
  for (int n = 0; n < 2000; ++n) {
    double th[6], pose[6], R[3][3], rpy[3];
    random_theta(&seed, n < 1000 ? 1.0 : 2.5, th);
    assert_int_equal(d6_fk(&p, th, pose), D6_OK);
    const double rz[3] = {0, 0, th[5]}, rx[3] = {th[3], 0, 0}, ry[3] = {0, th[4], 0};
    double Rz[3][3], Rx[3][3], Ry[3][3], T[3][3], Rf[3][3];
    se3_rot_from_rpy(rz, Rz);
    se3_rot_from_rpy(rx, Rx);
    se3_rot_from_rpy(ry, Ry);
    mat3_mul(Rz, Rx, T);
    mat3_mul(T, Ry, Rf);
    se3_rot_from_rpy(pose + 3, R);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) worst = fmax(worst, fabs(R[i][j] - Rf[i][j]));
    se3_rpy_from_rot(Rf, rpy);
    worst = fmax(worst, maxabs_diff(rpy, pose + 3, 3));
  }
  print_message("orientation vs se3: max diff %.3g\n", worst);
  assert_true(worst < 1e-13);
}

/* --- inverse wrench ---------------------------------------------------------- */

/// inverse(forward(θ)) = θ cold and warm; warm from a nearby guess gives the
/// same solution in fewer steps.
static void test_inverse_wrench_identity(void **state) {
  (void)state;
  uint64_t seed = 6;
  for (int v = 0; v < NVAR; ++v) {
    d6_params_t p;
    params_for(v, &p);
    double worst = 0.0, worst_pose = 0.0, worst_warm = 0.0;
    int iters_cold = 0, iters_warm = 0, max_cold = 0;
    for (int n = 0; n < 2000 + NGRID; ++n) {
      double th[6], w[6], pose[6], sol[6], spose[6], guess[6], solw[6];
      if (n < NGRID) {
        grid_theta(n, th);
      } else {
        random_theta(&seed, 1.0, th);
      }
      assert_int_equal(d6_wrench(&p, th, w, pose), D6_OK);
      d6_solver_info_t ic, iw;
      assert_int_equal(d6_inverse_wrench(&p, w, NULL, NULL, sol, spose, &ic), D6_OK);
      worst = fmax(worst, maxabs_diff(th, sol, 6));
      worst_pose = fmax(worst_pose, maxabs_diff(pose, spose, 6));
      for (int i = 0; i < 6; ++i) {
        guess[i] = th[i] + uni(&seed, -0.02, 0.02);
      }
      assert_int_equal(d6_inverse_wrench(&p, w, guess, NULL, solw, NULL, &iw), D6_OK);
      worst_warm = fmax(worst_warm, maxabs_diff(sol, solw, 6));
      assert_true(ic.residual_norm <= 1e-9 && iw.residual_norm <= 1e-9);
      iters_cold += ic.iterations;
      iters_warm += iw.iterations;
      max_cold = ic.iterations > max_cold ? ic.iterations : max_cold;
    }
    print_message("inverse wrench (%s): max |dtheta| = %.3g, |dpose| = %.3g, warm vs cold %.3g; "
                  "mean iterations cold %.2f (max %d), warm %.2f\n",
                  d6_variant_name(p.variant), worst, worst_pose, worst_warm,
                  iters_cold / (double)(2000 + NGRID), max_cold,
                  iters_warm / (double)(2000 + NGRID));
    assert_true(worst < 1e-12 && worst_pose < 1e-12 && worst_warm < 1e-12);
    assert_true(iters_warm < iters_cold);
  }
}

static void test_inverse_wrench_status(void **state) {
  (void)state;
  d6_params_t p;
  d6_params_default(&p);
  double th[6] = {0}, pose[6];
  d6_solver_info_t info;
  // Zero wrench: the neutral pose, no step needed.
  const double zero[6] = {0};
  assert_int_equal(d6_inverse_wrench(&p, zero, NULL, NULL, th, pose, &info), D6_OK);
  assert_int_equal(info.iterations, 0);
  // A moment beyond k_s·0.6 about z needs θ6 outside the range.
  const double big[6] = {0, 0, 0, 0, 0, 0.5};
  assert_int_equal(d6_inverse_wrench(&p, big, NULL, NULL, th, pose, &info), D6_ERR_OUT_OF_RANGE);
  assert_true(fabs(th[5] - 0.5 / p.k_s_nm_per_rad) < 1e-9);
  // A large force needs crank angles beyond the range.
  const double push[6] = {0, 0, 40.0, 0, 0, 0};
  assert_int_equal(d6_inverse_wrench(&p, push, NULL, NULL, th, pose, &info), D6_ERR_OUT_OF_RANGE);
  // Iteration bound.
  d6_solver_opts_t o;
  d6_solver_opts_default(&o);
  o.max_iterations = 1;
  const double w[6] = {8.0, -6.0, 10.0, 0.2, -0.2, 0.3};
  assert_int_equal(d6_inverse_wrench(&p, w, NULL, &o, th, pose, &info), D6_ERR_NOT_CONVERGED);
  assert_int_equal(info.iterations, 1);
  assert_true(info.residual_norm > 1e-9);
  // Non-finite target or guess: rejected, outputs untouched.
  double keep[6] = {7, 7, 7, 7, 7, 7};
  const double nanw[6] = {0, NAN, 0, 0, 0, 0};
  assert_int_equal(d6_inverse_wrench(&p, nanw, NULL, NULL, keep, NULL, NULL), D6_ERR_NONFINITE);
  const double g[6] = {0, 0, INFINITY, 0, 0, 0};
  assert_int_equal(d6_inverse_wrench(&p, zero, g, NULL, keep, NULL, NULL), D6_ERR_NONFINITE);
  for (int i = 0; i < 6; ++i) {
    assert_true(keep[i] == 7.0);
  }
  // A far warm start still finds the same solution as the cold start.
  const double far[6] = {0.5, -0.5, 0.5, -0.5, 0.5, -0.5};
  const double target[6] = {1.0, 2.0, 3.0, 0.01, 0.02, 0.03};
  double a[6], b[6];
  assert_int_equal(d6_inverse_wrench(&p, target, NULL, NULL, a, NULL, NULL), D6_OK);
  assert_int_equal(d6_inverse_wrench(&p, target, far, NULL, b, NULL, NULL), D6_OK);
  assert_true(maxabs_diff(a, b, 6) < 1e-9);
}

/// The published ranges are reached inside the joint range: at the box's
/// faces forces reach ≈ 15 N (x, y) and moments k_s·0.6.
static void test_range_matches_published(void **state) {
  (void)state;
  d6_params_t p;
  d6_params_default(&p);
  double fmax_xy = 0.0, mmax = 0.0;
  for (int n = 0; n < NGRID; ++n) {
    double th[6], w[6], J[6][6];
    grid_theta(n, th);
    assert_int_equal(d6_wrench(&p, th, w, NULL), D6_OK);
    assert_int_equal(d6_jacobian(&p, th, J), D6_OK);
    assert_int_equal(d6_wrench_jacobian(&p, th, J), D6_OK);
    fmax_xy = fmax(fmax_xy, fmax(fabs(w[0]), fabs(w[1])));
    mmax = fmax(mmax, fmax(fabs(w[3]), fmax(fabs(w[4]), fabs(w[5]))));
  }
  print_message("grid: max |Fx|,|Fy| = %.2f N, max |M| = %.3f N m\n", fmax_xy, mmax);
  assert_true(fmax_xy > 14.4);
  assert_true(mmax > 0.33);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_defaults),
      cmocka_unit_test(test_names_and_validation),
      cmocka_unit_test(test_counts),
      cmocka_unit_test(test_check_range),
      cmocka_unit_test(test_fk_ik_roundtrip),
      cmocka_unit_test(test_ik_fk_roundtrip),
      cmocka_unit_test(test_unreachable_and_nonfinite),
      cmocka_unit_test(test_jacobian_fd),
      cmocka_unit_test(test_wrench_jacobian_fd),
      cmocka_unit_test(test_force_is_virtual_work),
      cmocka_unit_test(test_moment_and_torque_form),
      cmocka_unit_test(test_orientation_matches_se3),
      cmocka_unit_test(test_inverse_wrench_identity),
      cmocka_unit_test(test_inverse_wrench_status),
      cmocka_unit_test(test_range_matches_published),
      cmocka_unit_test(test_neutral_pose),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
