#pragma once
/// @file world.hpp
/// The ODE world that replaces the two arms: per "rig" an arm servo model
/// drives the flange kinematically, a rigid TCP body hangs on the Delta6
/// spring (compliance.hpp), and optionally a clamp holds the TCP or a rigid
/// plate offers contact. The world steps at a fixed period (1 kHz by default);
/// after every step each rig's encoders are sampled and run through its
/// sensing pipeline, as the sensor MCU streams at 1 kHz.
///
/// Frames: world G has its z axis along the tool direction (flange → TCP →
/// environment; "down" in the lab). No gravity: the real sensor is zeroed at
/// its neutral pose with the tool attached, which removes the static load.
#include <ode/ode.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "control/types.hpp"
#include "geometry/pose.hpp"
#include "world/arm_model.hpp"
#include "world/compliance.hpp"

namespace d6sim {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// The pose helpers (host/geometry, on se3.h): R = Rx(φ)·Ry(ϑ)·Rz(ψ) and back,
/// ω = J_XYZ(rpy)·rates, vec(T(a)⁻¹·T(b)) (e.g. the TCP pose in the flange
/// frame) and vec(T(a)·T(b)), the same the controllers use.
using d6::geometry::omega_from_rates;
using d6::geometry::pose_between;
using d6::geometry::pose_compose;
using d6::geometry::rot_from_rpy;
using d6::geometry::rpy_from_rot;

struct RigConfig {
  std::string name = "rig";
  ArmProfile arm;
  ComplianceParams compliance;
  double tcp_mass_kg = 0.2;
  double tcp_inertia_kgm2 = 1.8e-4;  ///< about each axis
  double tip_radius_m = 0.01;        ///< contact sphere whose far point is the TCP
  std::string sensing = "fixed";  ///< the firmware pipeline (common/d6fix) by default
  double encoder_noise_counts = 0.0;
  uint32_t seed = 1;
  Vec6 flange0 = Vec6::Zero();       ///< initial flange pose in G; the TCP starts relaxed
};

struct PlateConfig {
  double z_m = 0.0;                ///< plate surface at world z = z_m, TCP on the z < z_m side
  double mu = 0.3;                 ///< Coulomb friction coefficient
  double stiffness_npm = 2e5;      ///< contact stiffness (rigid against the Delta6's ~600 N/m)
  double damping_nspm = 200.0;     ///< contact damping
};

class World;

class Rig {
 public:
  ArmServo &arm() { return arm_; }
  const ArmServo &arm() const { return arm_; }
  const RigConfig &config() const { return cfg_; }
  Vec6 flange_pose() const { return arm_.pose(); }
  Vec6 tcp_pose() const;                  ///< TCP pose in G
  Vec6 tcp_twist() const;                 ///< [v; ω] of the TCP in G
  /// True relative pose and spring state (ground truth, not the measurement).
  const SpringState &spring() const { return spring_; }
  Vec6 tcp_rel_pose_true() const;
  /// Latest sensor measurement (after encoders and the sensing pipeline).
  const WrenchSample &sample() const { return sample_; }
  const int32_t *counts() const { return counts_; }
  /// Contact wrench of the plate on the TCP, in G, of the last step.
  const Vec6 &contact_wrench() const { return contact_; }
  /// External wrench (in G, at the TCP) applied during the next steps, e.g. the hand.
  void set_external_wrench(const Vec6 &w) { ext_ = w; }
  const Vec6 &external_wrench() const { return ext_; }
  /// Holds the TCP at its current pose (the leader clamp). Idempotent.
  void clamp();
  bool clamped() const { return clamp_ != nullptr; }
  void add_plate(const PlateConfig &p);
  bool has_plate() const { return plate_ != nullptr; }
  /// Number of steps in which d6_ik failed (TCP outside the mechanism's reach).
  uint64_t ik_failures() const { return ik_failures_; }
  /// Number of sensor samples the sensing pipeline reported invalid (range
  /// check, saturation, unreachable pose).
  uint64_t invalid_samples() const { return invalid_samples_; }

 private:
  friend class World;
  Rig(World &w, const RigConfig &cfg);
  void apply_forces();
  void after_step(int64_t t_ns);
  World &w_;
  RigConfig cfg_;
  ArmServo arm_;
  dBodyID body_ = nullptr;
  dGeomID tip_ = nullptr;
  dSpaceID space_ = nullptr;
  dGeomID plate_ = nullptr;
  PlateConfig plate_cfg_;
  dJointID clamp_ = nullptr;
  SpringState spring_;
  Vec6 last_good_wrench_ = Vec6::Zero();
  Encoders enc_;
  std::unique_ptr<SensingPipeline> sensing_;
  int32_t counts_[D6_JOINTS] = {0, 0, 0, 0, 0, 0};
  WrenchSample sample_;
  Vec6 contact_ = Vec6::Zero();
  Vec6 ext_ = Vec6::Zero();
  uint64_t ik_failures_ = 0;
  uint64_t invalid_samples_ = 0;
};

class World {
 public:
  explicit World(double dt_s = 1e-3);
  ~World();
  World(const World &) = delete;
  World &operator=(const World &) = delete;
  Rig &add_rig(const RigConfig &cfg);
  /// One physics step: arm servos, spring and external forces, contact, ODE
  /// step, then encoder sampling and sensing.
  void step();
  int64_t t_ns() const { return t_ns_; }
  double t_s() const { return 1e-9 * static_cast<double>(t_ns_); }
  double dt_s() const { return dt_; }
  int64_t dt_ns() const { return dt_ns_; }

 private:
  friend class Rig;
  static void near_cb(void *data, dGeomID a, dGeomID b);
  dWorldID world_;
  dJointGroupID contacts_;
  std::vector<std::unique_ptr<Rig>> rigs_;
  std::vector<dJointFeedback> feedback_;
  std::vector<Rig *> feedback_rig_;
  std::vector<bool> feedback_tcp_is_1_;
  Rig *colliding_ = nullptr;
  double dt_;
  int64_t dt_ns_;
  int64_t t_ns_ = 0;
};

}  // namespace d6sim
