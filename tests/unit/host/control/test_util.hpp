#pragma once
// Shared helpers for the control unit tests (CMocka from C++).
// C++ and library headers first: cmocka.h defines a fail() macro that
// collides with std::basic_ios::fail().
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "control/admittance.hpp"
#include "control/coupling.hpp"
#include "control/follower.hpp"
#include "control/inverse_force_map.hpp"
#include "control/leader.hpp"
#include "control/notch.hpp"
#include "control/pid.hpp"
#include "control/types.hpp"
#include "control/watchdog.hpp"
#include "cmocka.hpp"

namespace t {

using d6::control::Vec6;

/// Fails the test with a message when |a − b| > tol.
#define NEAR(a, b, tol)                                                                         \
  do {                                                                                          \
    const double na_ = (a), nb_ = (b), nt_ = (tol);                                             \
    if (!(std::fabs(na_ - nb_) <= nt_)) {                                                       \
      print_error("%s:%d: |%s - %s| = |%.12g - %.12g| = %.3g > %.3g\n", __FILE__, __LINE__, #a, \
                  #b, na_, nb_, std::fabs(na_ - nb_), nt_);                                     \
      fail();                                                                                   \
    }                                                                                           \
  } while (0)

#define NEAR6(a, b, tol)                                          \
  do {                                                            \
    const Vec6 va_ = (a), vb_ = (b);                              \
    for (int k_ = 0; k_ < 6; ++k_) NEAR(va_[k_], vb_[k_], (tol)); \
  } while (0)

#define EXPECT_PARAM(err, name)                                                        \
  do {                                                                                 \
    const d6::control::ParamError e_ = (err);                                          \
    if (e_.parameter != std::string(name)) {                                           \
      print_error("%s:%d: expected rejection of '%s', got '%s'\n", __FILE__, __LINE__, \
                  std::string(name).c_str(), e_.message().c_str());                    \
      fail();                                                                          \
    }                                                                                  \
  } while (0)

/// Uniform random 6-vector with per-axis half ranges.
inline Vec6 rand6(std::mt19937_64 &g, const Vec6 &half) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec6 v;
  for (int i = 0; i < 6; ++i) v[i] = u(g) * half[i];
  return v;
}

/// Rotation matrix of a pose (intrinsic XYZ), as Eigen.
inline Eigen::Matrix3d rot(const Vec6 &pose) {
  double R[3][3];
  const double rpy[3] = {pose[3], pose[4], pose[5]};
  se3_rot_from_rpy(rpy, R);
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = R[r][c];
  return M;
}

/// Rodrigues: exp([w]×).
inline Eigen::Matrix3d expso3(const Eigen::Vector3d &w) {
  const double th = w.norm();
  Eigen::Matrix3d K;
  K << 0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0;
  if (th < 1e-14) return Eigen::Matrix3d::Identity() + K;
  return Eigen::Matrix3d::Identity() + std::sin(th) / th * K +
         (1 - std::cos(th)) / (th * th) * K * K;
}

/// Rotation angle between two rotation matrices.
inline double rot_dist(const Eigen::Matrix3d &a, const Eigen::Matrix3d &b) {
  const Eigen::Matrix3d d = a.transpose() * b;
  const Eigen::Vector3d v(d(2, 1) - d(1, 2), d(0, 2) - d(2, 0), d(1, 0) - d(0, 1));
  return std::atan2(0.5 * v.norm(), 0.5 * (d.trace() - 1.0));
}

}  // namespace t
