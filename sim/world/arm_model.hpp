#pragma once
/// @file arm_model.hpp
/// A position-controlled arm as seen from its Cartesian servo interface (the
/// paper's WOS `rt-move-cartesian` at f_c): the flange follows commanded poses
/// with a transport delay, a finite servo bandwidth (critically shaped second
/// order per axis) and velocity/acceleration limits. Commands may arrive at any
/// rate; the arm samples the latest one at f_c (latest-sample hold), as a real
/// controller fed over a socket does.
///
/// Pose vectors are [x y z φ ϑ ψ] (m, rad, intrinsic XYZ, se3.h). The servo runs
/// per component on this vector, which is exact for translation and accurate for
/// the small rotations of these experiments.
#include <Eigen/Core>

#include <cstdint>
#include <deque>
#include <string>

namespace d6sim {

using Vec6 = Eigen::Matrix<double, 6, 1>;

/// Parameters of one arm's servo behaviour.
struct ArmProfile {
  std::string name = "generic";
  double f_c_hz = 250.0;          ///< rate at which the arm samples commands
  double delay_s = 0.0;           ///< transport delay from command sample to servo reference
  double bandwidth_hz = 10.0;     ///< natural frequency of the servo's second-order response
  double damping_ratio = 1.0;     ///< damping ratio of that response
  double v_max_mps = 1.0;         ///< TCP translational speed limit
  double a_max_mps2 = 10.0;       ///< translational acceleration limit
  double w_max_radps = 3.0;       ///< rotational rate limit (per Euler component)
  double alpha_max_radps2 = 30.0; ///< rotational acceleration limit
  /// What the arm's state interface reports as the flange pose: false = the
  /// measured pose (encoders); true = the last command it accepted (the
  /// interpolator's setpoint, as e.g. libfranka's O_T_EE_c/O_T_EE_d).
  bool report_commanded = false;
  /// The commanded report also says which command it is (the client's
  /// sequence number); false: it does not (0, unknown to the client).
  bool report_seq = true;
};

/// Throws std::invalid_argument naming the first bad field.
void validate(const ArmProfile &p);

class ArmServo {
 public:
  /// The arm starts at rest at pose0 with pose0 as its command.
  ArmServo(const ArmProfile &profile, const Vec6 &pose0);

  /// Latest command from the client (held until replaced). Non-finite
  /// commands are rejected (returns false, the previous command stays), as a
  /// real arm driver refuses them. `seq` is the client's number for this
  /// command (0: none); the state reports the one it contains.
  bool command(const Vec6 &pose, uint64_t seq = 0);

  /// Advances the flange by dt_s to time t_ns + dt_s (t_ns: current time).
  void step(int64_t t_ns, double dt_s);

  const Vec6 &pose() const { return pose_; }
  /// The flange pose the arm's state interface reports (see ArmProfile::report_commanded).
  const Vec6 &reported_pose() const { return prof_.report_commanded ? sampled_cmd_ : pose_; }
  /// The client's sequence number of the command the reported pose is (commanded
  /// report); 0 for a measured report, which is no single command.
  uint64_t reported_command_seq() const {
    return prof_.report_commanded && prof_.report_seq ? sampled_seq_ : 0;
  }
  /// Euler-rate vector d/dt pose (linear velocity and XYZ Euler rates).
  const Vec6 &rate() const { return vel_; }
  /// The reference the servo currently tracks (after sampling and delay).
  const Vec6 &reference() const { return ref_; }
  const ArmProfile &profile() const { return prof_; }
  uint64_t commands_sampled() const { return sampled_; }

 private:
  struct Pending {
    int64_t release_ns;
    Vec6 pose;
  };
  ArmProfile prof_;
  Vec6 pose_, vel_, ref_, latest_cmd_, sampled_cmd_;
  std::deque<Pending> fifo_;
  int64_t period_ns_;
  int64_t delay_ns_;
  int64_t next_sample_ns_ = 0;
  uint64_t sampled_ = 0;
  uint64_t latest_seq_ = 0, sampled_seq_ = 0;
};

}  // namespace d6sim
