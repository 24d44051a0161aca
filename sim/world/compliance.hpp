#pragma once
/// @file compliance.hpp
/// The Delta6 between flange M and TCP T as a 6-DOF spring: joint angles from
/// the relative pose by d6_ik, spring wrench by d6_wrench (the external wrench
/// on the TCP that holds the springs at that deflection; the springs push on
/// the TCP with its negative), plus a small viscous damping. Also the 14-bit
/// encoders and the sensing pipeline interface (counts → wrench): the
/// firmware's fixed-point pipeline (common/d6fix, the default in the sim) and
/// the double model (common/delta6, its reference) behind the same call.
#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "delta6/delta6.h"

namespace d6sim {

using Vec6 = Eigen::Matrix<double, 6, 1>;

struct ComplianceParams {
  d6_params_t d6{};               ///< geometry, springs, variant, ranges
  double damping_lin_ns_per_m = 2.0;   ///< viscous damping on the relative TCP velocity
  double damping_ang_nms_per_rad = 0.002;  ///< on the relative angular velocity
};

/// Spring state at one relative pose.
struct SpringState {
  d6_status_t status = D6_OK;
  double theta_rad[D6_JOINTS] = {0, 0, 0, 0, 0, 0};
  Vec6 wrench_tcp = Vec6::Zero();  ///< d6_wrench(θ): external wrench holding the deflection, TCP frame
};

/// θ = d6_ik(rel_pose), wrench = d6_wrench(θ). rel_pose is the TCP pose in
/// the flange (sensor base) frame. On an IK failure status says why and the
/// wrench is zero.
SpringState spring_state(const d6_params_t &p, const double rel_pose[6]);

/// The relaxed relative pose FK(0) (about (0, 0, 0.1673 m, 0, 0, 0)).
Vec6 neutral_pose(const d6_params_t &p);

/// The six absolute 14-bit encoders with the zero offsets taken at the neutral
/// pose. Produces the signed differences (count − zero) that the firmware sends.
class Encoders {
 public:
  /// noise_counts: standard deviation of Gaussian noise added before rounding.
  Encoders(const d6_params_t &p, double noise_counts, uint32_t seed);
  /// Physical angle θ (SDK sign convention) → count differences, quantised to
  /// 16384 counts per turn, wrapped into the 14-bit range.
  void counts(const double theta_rad[D6_JOINTS], int32_t out[D6_JOINTS]);

 private:
  d6_params_t p_;
  double noise_;
  std::mt19937 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
};

/// One measurement out of the sensing pipeline.
struct WrenchSample {
  int64_t t_ns = 0;
  bool valid = false;
  int status = 0;                  ///< pipeline-specific status (d6_status_t for the double model)
  Vec6 wrench_tcp = Vec6::Zero();  ///< measured TCP wrench, TCP frame
  Vec6 pose_rel = Vec6::Zero();    ///< measured TCP pose in the flange frame
};

/// counts → wrench and pose. Implementations: the double model and the
/// fixed-point firmware pipeline (common/d6fix), below.
class SensingPipeline {
 public:
  virtual ~SensingPipeline() = default;
  virtual WrenchSample process(int64_t t_ns, const int32_t counts[D6_JOINTS]) = 0;
  virtual std::string name() const = 0;
};

/// counts → θ (d6_theta_from_counts) → d6_wrench (common/delta6, double).
class DoubleModelPipeline : public SensingPipeline {
 public:
  explicit DoubleModelPipeline(const d6_params_t &p) : p_(p) {}
  WrenchSample process(int64_t t_ns, const int32_t counts[D6_JOINTS]) override;
  std::string name() const override { return "double"; }

 private:
  d6_params_t p_;
};

/// The firmware's fixed-point pipeline (common/d6fix, integer only): the
/// signed count differences are turned back into raw 14-bit words with zero
/// offsets, then d6fix_update (range check, angles, FK, wrench) as on the
/// sensor MCU; outputs converted to SI. Wire quantisation is not applied
/// (the full-resolution state is used, as delta6d would get it over CAN at
/// the wire scales of can/d6_can.h, 2 mN / 2 µm, only after d6fix_to_wire;
/// see `wire` below).
class FixedPointPipeline : public SensingPipeline {
 public:
  /// wire: also round through the CAN wire scales (d6fix_to_wire).
  FixedPointPipeline(const d6_params_t &p, bool wire);
  WrenchSample process(int64_t t_ns, const int32_t counts[D6_JOINTS]) override;
  std::string name() const override { return wire_ ? "fixed-wire" : "fixed"; }

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
  bool wire_;
};

/// Factory by name ("double", "fixed", "fixed-wire"); throws std::invalid_argument on an unknown name.
std::unique_ptr<SensingPipeline> make_sensing(const std::string &name, const d6_params_t &p);

}  // namespace d6sim
