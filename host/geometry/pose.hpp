#pragma once
/// @file pose.hpp
/// Eigen pose helpers on common/se3 (se3.h), header-only: the 6-vector and
/// 3-vector types, rotation ↔ intrinsic XYZ Euler angles, Euler rates → ω, and
/// the pose-only ⊕ / ⊖ operators. Shared by the controllers (host/control),
/// the node classes (host/nodes) and the simulated world (sim/world), so each
/// computes a pose the same way.
///
/// Conventions (docs/architecture.md): pose X = [x y z φ ϑ ψ] (m, rad),
/// R = Rx(φ)·Ry(ϑ)·Rz(ψ); T(X) is the homogeneous transform of X.
/// Pure functions: no state, no I/O.
#include <Eigen/Core>

#include <cmath>

#include "se3/se3.h"

namespace d6 {
namespace geometry {

/// A 6-vector: pose, twist, wrench or per-axis parameter ([lin ×3, ang ×3]).
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec3 = Eigen::Matrix<double, 3, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;

/// Builds a Vec6 from six numbers.
inline Vec6 vec6(double a, double b, double c, double d, double e, double f) {
  Vec6 v;
  v << a, b, c, d, e, f;
  return v;
}

/// A Vec6 from a C array of six doubles (e.g. an LCM message field) and back.
inline Vec6 vec6_from(const double (&a)[6]) {
  Vec6 v;
  for (int i = 0; i < 6; ++i) v[i] = a[i];
  return v;
}
inline void vec6_to(const Vec6 &v, double (&a)[6]) {
  for (int i = 0; i < 6; ++i) a[i] = v[i];
}

/// True if all six values are finite.
inline bool all_finite(const Vec6 &v) {
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

/// R = Rx(φ)·Ry(ϑ)·Rz(ψ) (se3_rot_from_rpy).
inline Mat3 rot_from_rpy(const Vec3 &rpy) {
  double r[3] = {rpy[0], rpy[1], rpy[2]}, R[3][3];
  se3_rot_from_rpy(r, R);
  Mat3 M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M(i, j) = R[i][j];
  return M;
}

/// The intrinsic XYZ angles of R, on se3.h's branch (se3_rpy_from_rot).
inline Vec3 rpy_from_rot(const Mat3 &M) {
  double R[3][3], r[3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R[i][j] = M(i, j);
  se3_rpy_from_rot(R, r);
  return Vec3(r[0], r[1], r[2]);
}

/// ω = J_XYZ(rpy)·rates (se3_euler_rate_jacobian): angular velocity in the
/// parent frame from the Euler-angle rates.
inline Vec3 omega_from_rates(const Vec3 &rpy, const Vec3 &rates) {
  double r[3] = {rpy[0], rpy[1], rpy[2]}, J[3][3];
  se3_euler_rate_jacobian(r, J);
  Vec3 w;
  for (int i = 0; i < 3; ++i) w[i] = J[i][0] * rates[0] + J[i][1] * rates[1] + J[i][2] * rates[2];
  return w;
}

/// Pose-only ⊕: vec(T(a)·T(b)) (a: A in G, b: B in A → B in G).
inline Vec6 pose_compose(const Vec6 &a, const Vec6 &b) {
  Vec6 o;
  se3_pose_compose(a.data(), b.data(), o.data());
  return o;
}
/// Pose-only ⊖: vec(T(a)·T(b)⁻¹).
inline Vec6 pose_difference(const Vec6 &a, const Vec6 &b) {
  Vec6 o;
  se3_pose_difference(a.data(), b.data(), o.data());
  return o;
}
/// Pose of b seen from a: vec(T(a)⁻¹·T(b)).
inline Vec6 pose_between(const Vec6 &a, const Vec6 &b) {
  Vec6 o;
  se3_pose_between(a.data(), b.data(), o.data());
  return o;
}

}  // namespace geometry
}  // namespace d6
