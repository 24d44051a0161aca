// host/geometry (pose.hpp): properties over random poses with a fixed seed.
//  - rpy_from_rot(rot_from_rpy(r)) == r on the principal branch, R orthonormal;
//  - pose_between(a, pose_compose(a, b)) == b, pose_difference(pose_compose(a, b), b) == a;
//  - omega_from_rates matches the angular velocity from finite differences of R;
//  - vec6_from / vec6_to round trip, all_finite rejects NaN and ±inf.
#include <Eigen/Dense>

#include <cmath>
#include <limits>

#include "d6_splitmix.h"
#include "geometry/pose.hpp"
// CMocka last: its fail() macro clashes with the standard library headers.
#include "cmocka.hpp"

using namespace d6::geometry;

static double uni(uint64_t *s, double lo, double hi) { return lo + (hi - lo) * d6_splitmix_unit(s); }

static Vec6 random_pose(uint64_t *s) {
  // Pitch away from the gimbal lock (|ϑ| < π/2 − 0.1) so the angles are unique.
  return vec6(uni(s, -1, 1), uni(s, -1, 1), uni(s, -1, 1), uni(s, -3.0, 3.0), uni(s, -1.4, 1.4), uni(s, -3.0, 3.0));
}

static double max_abs(const Vec6 &v) { return v.cwiseAbs().maxCoeff(); }

static void test_rotation_round_trip(void **state) {
  (void)state;
  uint64_t s = 7;
  double worst = 0, worst_orth = 0;
  for (int i = 0; i < 10000; ++i) {
    const Vec3 r = random_pose(&s).tail<3>();
    const Mat3 R = rot_from_rpy(r);
    worst_orth = std::max(worst_orth, (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff());
    assert_true(std::fabs(R.determinant() - 1.0) < 1e-12);
    worst = std::max(worst, (rpy_from_rot(R) - r).cwiseAbs().maxCoeff());
  }
  assert_true(worst < 1e-9);
  assert_true(worst_orth < 1e-12);
  // R = Rx(φ)·Ry(ϑ)·Rz(ψ), intrinsic XYZ.
  const Vec3 r(0.3, -0.2, 0.5);
  const Mat3 expect = (Eigen::AngleAxisd(r[0], Vec3::UnitX()) * Eigen::AngleAxisd(r[1], Vec3::UnitY()) *
                       Eigen::AngleAxisd(r[2], Vec3::UnitZ()))
                          .toRotationMatrix();
  assert_true((rot_from_rpy(r) - expect).cwiseAbs().maxCoeff() < 1e-14);
}

static void test_compose_between_difference(void **state) {
  (void)state;
  uint64_t s = 11;
  double e1 = 0, e2 = 0, e3 = 0;
  for (int i = 0; i < 10000; ++i) {
    const Vec6 a = random_pose(&s), b = random_pose(&s);
    const Vec6 ab = pose_compose(a, b);
    e1 = std::max(e1, max_abs(pose_compose(a, pose_between(a, ab)) - ab));
    e2 = std::max(e2, max_abs(pose_between(a, a)));
    // ⊖ undoes ⊕ on the rotation matrices (angles may take the other branch).
    const Vec6 back = pose_difference(ab, b);
    e3 = std::max(e3, (rot_from_rpy(back.tail<3>()) - rot_from_rpy(a.tail<3>())).cwiseAbs().maxCoeff() +
                          (back.head<3>() - a.head<3>()).cwiseAbs().maxCoeff());
  }
  assert_true(e1 < 1e-9);
  assert_true(e2 < 1e-12);
  assert_true(e3 < 1e-9);
  // Translation composes in a's frame: a yawed 90° maps b's +x to G's +y.
  const Vec6 a = vec6(1, 2, 3, 0, 0, M_PI / 2), b = vec6(0.5, 0, 0, 0, 0, 0);
  assert_true(max_abs(pose_compose(a, b) - vec6(1, 2.5, 3, 0, 0, M_PI / 2)) < 1e-12);
}

static void test_omega_from_rates(void **state) {
  (void)state;
  uint64_t s = 13;
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 r = random_pose(&s).tail<3>();
    const Vec3 rates(uni(&s, -2, 2), uni(&s, -2, 2), uni(&s, -2, 2));
    const double h = 1e-6;
    const Mat3 dR = (rot_from_rpy(r + h * rates) - rot_from_rpy(r - h * rates)) / (2 * h);
    const Mat3 W = dR * rot_from_rpy(r).transpose();  // [ω]× in the parent frame
    const Vec3 w_fd(W(2, 1), W(0, 2), W(1, 0));
    worst = std::max(worst, (omega_from_rates(r, rates) - w_fd).cwiseAbs().maxCoeff());
  }
  assert_true(worst < 1e-6);
}

static void test_arrays_and_finite(void **state) {
  (void)state;
  const double a[6] = {1, -2, 3.5, 0.25, -0.5, 6};
  double b[6] = {0};
  vec6_to(vec6_from(a), b);
  for (int i = 0; i < 6; ++i) assert_true(a[i] == b[i]);
  assert_true(all_finite(vec6_from(a)));
  for (int i = 0; i < 6; ++i) {
    for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                       -std::numeric_limits<double>::infinity()}) {
      Vec6 v = vec6_from(a);
      v[i] = bad;
      assert_false(all_finite(v));
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rotation_round_trip),
      cmocka_unit_test(test_compose_between_difference),
      cmocka_unit_test(test_omega_from_rates),
      cmocka_unit_test(test_arrays_and_finite),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
