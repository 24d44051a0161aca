// The 250 Hz -> 1 kHz pose interpolator (host/arm/fr3/interp.hpp):
// properties over random target sequences (steps, random walks, large
// rotations; fixed seed). The output pose is differentiated as the robot does
// (backward Euler at 1 ms: translation, and the rotation vector of
// R_k R_{k-1}^T): velocity, acceleration and jerk never above the limits, no
// jump for any target step, convergence to the final target, non-finite or
// non-rotation targets refused.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "arm/fr3/interp.hpp"
#include "d6_splitmix.h"
#include "cmocka.hpp"

using namespace d6::fr3;
using Eigen::Isometry3d;
using Eigen::Vector3d;

namespace {
const double kDt = 0.001;

double uni(uint64_t *s, double lo, double hi) { return lo + (hi - lo) * d6_splitmix_unit(s); }

Isometry3d pose(const Vector3d &p, const Vector3d &phi) {
  Isometry3d T = Isometry3d::Identity();
  double n = phi.norm();
  if (n > 0) T.linear() = Eigen::AngleAxisd(n, phi / n).toRotationMatrix();
  T.translation() = p;
  return T;
}

Vector3d rotvec(const Eigen::Matrix3d &R) {
  Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

/// Backward-Euler derivatives of the commanded stream, as the robot takes them.
struct Differ {
  bool have = false;
  int n = 0;
  Isometry3d prev;
  Vector3d v[2] = {Vector3d::Zero(), Vector3d::Zero()}, a[2] = {Vector3d::Zero(), Vector3d::Zero()};
  double peak_v[2] = {0, 0}, peak_a[2] = {0, 0}, peak_j[2] = {0, 0};
  void add(const Isometry3d &T) {
    if (have) {
      Vector3d nv[2] = {(T.translation() - prev.translation()) / kDt,
                        rotvec(T.linear() * prev.linear().transpose()) / kDt};
      for (int k = 0; k < 2; ++k) {
        Vector3d na = (nv[k] - v[k]) / kDt;
        Vector3d nj = (na - a[k]) / kDt;
        peak_v[k] = std::max(peak_v[k], nv[k].norm());
        if (n >= 1) peak_a[k] = std::max(peak_a[k], na.norm());
        if (n >= 2) peak_j[k] = std::max(peak_j[k], nj.norm());
        v[k] = nv[k];
        a[k] = na;
      }
      ++n;
    }
    prev = T;
    have = true;
  }
};

void check_peaks(const Differ &d, const MotionLimits &l) {
  const AxisLimits *al[2] = {&l.trans, &l.rot};
  for (int k = 0; k < 2; ++k) {
    // Rounding of the finite differences: 1e-6 relative on v, more on a and j
    // (differences of differences of poses near 1 m).
    if (d.peak_v[k] > al[k]->v * (1 + 1e-6) || d.peak_a[k] > al[k]->a * (1 + 1e-3) + 1e-6 ||
        d.peak_j[k] > al[k]->j * (1 + 1e-3) + 1e-3)
      fail_msg("%s: peak v %.6g (limit %.6g), a %.6g (%.6g), j %.6g (%.6g)", k ? "rotation" : "translation",
               d.peak_v[k], al[k]->v, d.peak_a[k], al[k]->a, d.peak_j[k], al[k]->j);
  }
}

void run_sequence(uint64_t *s, const MotionLimits &lim, int kind, Differ &d, double &settle_s) {
  PoseInterpolator ip(lim);
  Vector3d p0(uni(s, 0.2, 0.6), uni(s, -0.3, 0.3), uni(s, 0.2, 0.6));
  Vector3d r0(uni(s, -1, 1), uni(s, -1, 1), uni(s, -1, 1));
  Isometry3d start = pose(p0, r0);
  ip.reset(start);
  d.add(ip.pose());
  Vector3d p = p0, r = Vector3d::Zero();
  const int targets = 250 * 2;  // 2 s of 250 Hz targets
  for (int t = 0; t < targets; ++t) {
    if (kind == 0) {  // occasional large steps
      if (d6_splitmix64(s) % 50 == 0) {
        p = p0 + Vector3d(uni(s, -0.3, 0.3), uni(s, -0.3, 0.3), uni(s, -0.3, 0.3));
        r = Vector3d(uni(s, -0.8, 0.8), uni(s, -0.8, 0.8), uni(s, -0.8, 0.8));
      }
    } else if (kind == 1) {  // teleop-like random walk with small steps
      p += Vector3d(uni(s, -1, 1), uni(s, -1, 1), uni(s, -1, 1)) * 0.004;
      r += Vector3d(uni(s, -1, 1), uni(s, -1, 1), uni(s, -1, 1)) * 0.01;
    } else {  // a new random target every cycle (worst case: noise)
      p = p0 + Vector3d(uni(s, -0.05, 0.05), uni(s, -0.05, 0.05), uni(s, -0.05, 0.05));
      r = Vector3d(uni(s, -0.2, 0.2), uni(s, -0.2, 0.2), uni(s, -0.2, 0.2));
    }
    Isometry3d target = pose(p, Vector3d::Zero());
    target.linear() = pose(Vector3d::Zero(), r).linear() * start.linear();
    assert_true(ip.set_target(target));
    for (int k = 0; k < 4; ++k) {
      Isometry3d before = ip.pose();
      Isometry3d T = ip.step();
      d.add(T);
      // No jump: one step never moves more than v_max * dt.
      assert_true((T.translation() - before.translation()).norm() <= lim.trans.v * kDt * (1 + 1e-9));
      assert_true(ip.trans().v().norm() <= lim.trans.v && ip.rot().v().norm() <= lim.rot.v);
      assert_true(ip.trans().a().norm() <= lim.trans.a * (1 + 1e-12));
      assert_true(ip.trans().j().norm() <= lim.trans.j * (1 + 1e-12));
    }
  }
  // Targets stop: it converges to the last one and comes to rest.
  int steps = 0;
  while (steps < 10000 && (ip.distance() > 1e-7 || ip.trans().v().norm() > 1e-6 || ip.rot().v().norm() > 1e-6)) {
    d.add(ip.step());
    ++steps;
  }
  if (steps >= 10000) fail_msg("did not converge in 10 s (distance %.3g)", ip.distance());
  settle_s = std::max(settle_s, steps * kDt);
}

void test_random_sequences_within_limits(void **) {
  uint64_t seed = 0x5eed0f3;
  const MotionLimits lim = scaled(fr3_cartesian_limits(), 0.5);
  Differ total;
  double settle = 0;
  for (int kind = 0; kind < 3; ++kind)
    for (int rep = 0; rep < 12; ++rep) {
      Differ d;
      run_sequence(&seed, lim, kind, d, settle);
      check_peaks(d, lim);
      for (int k = 0; k < 2; ++k) {
        total.peak_v[k] = std::max(total.peak_v[k], d.peak_v[k]);
        total.peak_a[k] = std::max(total.peak_a[k], d.peak_a[k]);
        total.peak_j[k] = std::max(total.peak_j[k], d.peak_j[k]);
      }
    }
  printf("peaks over 36 sequences: trans v %.3f a %.3f j %.1f; rot v %.3f a %.3f j %.1f; slowest settle %.3f s\n",
         total.peak_v[0], total.peak_a[0], total.peak_j[0], total.peak_v[1], total.peak_a[1], total.peak_j[1],
         settle);
}

void test_step_is_not_a_jump(void **) {
  // A 0.5 m step of the target: the commanded pose starts moving at zero
  // velocity and ramps (first step moves at most j dt^3).
  const MotionLimits lim = scaled(fr3_cartesian_limits(), 0.5);
  PoseInterpolator ip(lim);
  ip.reset(Isometry3d::Identity());
  Isometry3d T = Isometry3d::Identity();
  T.translation() = Vector3d(0.5, 0, 0);
  assert_true(ip.set_target(T));
  Isometry3d first = ip.step();
  assert_true(first.translation().norm() <= lim.trans.j * kDt * kDt * kDt * (1 + 1e-9));
  Differ d;
  d.add(first);
  for (int i = 0; i < 5000; ++i) d.add(ip.step());
  check_peaks(d, lim);
  assert_true(ip.distance() < 1e-7);
  // The cruise speed is reached but never exceeded.
  assert_true(d.peak_v[0] > 0.5 * lim.trans.v);
}

void test_bad_targets_refused(void **) {
  PoseInterpolator ip(scaled(fr3_cartesian_limits(), 0.5));
  Isometry3d start = Isometry3d::Identity();
  start.translation() = Vector3d(0.3, 0, 0.5);
  ip.reset(start);
  Isometry3d bad = start;
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  assert_false(ip.set_target(bad));
  bad = start;
  bad.linear()(0, 0) = std::numeric_limits<double>::infinity();
  assert_false(ip.set_target(bad));
  bad = start;
  bad.linear() *= 2.0;  // not a rotation
  assert_false(ip.set_target(bad));
  bad = start;
  bad.linear()(2, 2) = -1;  // a reflection
  assert_false(ip.set_target(bad));
  for (int i = 0; i < 100; ++i) {
    Isometry3d T = ip.step();
    assert_true(T.isApprox(start, 1e-12));  // the refused targets never moved it
  }
}

void test_rotation_across_pi(void **) {
  // Targets rotating about z through +-pi relative to the start: the
  // commanded rotation stays continuous (no 2 pi flip).
  const MotionLimits lim = scaled(fr3_cartesian_limits(), 0.5);
  PoseInterpolator ip(lim);
  ip.reset(Isometry3d::Identity());
  Differ d;
  d.add(ip.pose());
  for (int t = 0; t < 1500; ++t) {
    double ang = 0.01 * t;  // 2.5 rad/s... at 250 Hz: 0.01 rad per target
    ip.set_target(pose(Vector3d::Zero(), Vector3d(0, 0, ang)));
    for (int k = 0; k < 4; ++k) d.add(ip.step());
  }
  check_peaks(d, lim);
}
}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_random_sequences_within_limits),
      cmocka_unit_test(test_step_is_not_a_jump),
      cmocka_unit_test(test_bad_targets_refused),
      cmocka_unit_test(test_rotation_across_pi),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
