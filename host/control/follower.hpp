#pragma once
/// @file follower.hpp
/// The follower-side Delta6 impedance controller (paper Sec. IV-C, Fig. 7),
/// realised as a position-based outer loop, one step per f^F_impd tick:
///
///   X      = ᴳχ_M ⊕ ᴹχ_T                       measured TCP pose (flange ⊕ Delta6)
///   e_p    = −vec_XYZ(T(X)⁻¹·T(X_d))           pose error "X − X_d" in the TCP frame
///   ĕ_v    = LP_τv[vec(T(X_k−1)⁻¹·T(X_k))/dt]  low-passed finite difference of the TCP pose
///                                              (damping_on = Velocity, default: eq. 5's B·Ẋ), or
///            LP_τv[(e_p,k − e_p,k−1)/dt]        of the pose error (VelocityError: B·ė)
///   W_d    = K ⊙ e_p + B ⊙ ĕ_v                 reference wrench: the *external* wrench eq. 5
///                                              prescribes, B·Ẋ + K·(X − X_d) = W_ext
///   W_err  = W − W_d                           W: measured Delta6 external wrench, TCP frame
///   Δ      = PID(W_err) = kp⊙W_err + ki⊙∫W_err dt + kd⊙dW_err/dt   (incremental pose, TCP frame)
///   ᴹχ̂_T   = ᴹχ_T ⊕ Δ⁻¹                        target Delta6 state: the TCP pulled back by Δ
///   ᴳχ̂_M   = (ᴳχ_M ⊕ ᴹχ_T) ⊖ ᴹχ̂_T             flange command (eq. 6) = flange advanced by Δ
///
/// Outstanding increments. Every command carries a sequence number
/// (FollowerCommand::seq). When the arm's reported flange state says which
/// command it already contains (FollowerInput::flange_command_seq) and that is
/// older than the last command sent, the increments sent since are not in the
/// report yet; eq. 6 then uses ᴳχ_M = report ⊕ vec(T(C_j)⁻¹·T(C_last)) (C_j: the
/// command the report contains, C_last: the last one sent) — for an arm that
/// reports its commanded pose, exactly C_last. Without that no increment sent
/// after the report's sample would survive into the next command.
///
/// Integral in contact only. The loop is incremental (the flange integrates Δ),
/// so the PID's integral term is a steady velocity bias ki·I per step that only
/// W_err can unwind (τ = kp/ki, 12.5 s in z). In free space W_err = −W_d is the
/// impedance's virtual force, not a force-regulation error, and integrating it
/// makes the free TCP drift from eq. 5; so I integrates only while the
/// measured wrench says the TCP is in contact (|W_i| ≥ contact_wrench_i on some
/// axis; released below half of it) and is cleared when contact is lost.
///
/// Sign and units. The flange advances by Δ in the TCP frame each step, so in
/// free space (W ≈ 0) Δ = −kp·K·e_p drives X toward X_d; in contact the
/// advance compresses the Delta6 by Δ and changes the measured wrench by
/// −K_d6·Δ = −K_d6·kp·W_err, i.e. W_err shrinks by the factor (1 − K_d6·kp)
/// per step (K_d6: the Delta6's Cartesian stiffness at neutral, from the
/// model: 326 N/m in x and y, 636 N/m in z, 0.639 N·m/rad per rotation axis). The paper does not
/// state the units of kp, ki; its numbers are consistent with **mm/N and mrad/(N·m)** (10⁻³ SI),
/// per control step, and ki on the time integral (mm/(N·s), mrad/(N·m·s)):
/// then the free-space loop gain per step kp·K is 0.03–0.125 (z: −3 dB near
/// 3 Hz at 150 Hz, as the paper reports), the damping term kp·B/dt ≤ 0.6
/// (stable with τ_v = 0.03 s), and the contact loop gain kp·K_d6 is
/// 0.013–0.16 (a fraction 3–16 % of the dead-beat kp = 1/K_d6 in translation).
/// With SI or degrees these gains would be unstable (README.md derives it).
/// Params hold the paper's numbers in the paper's units; configure() converts.
///
/// Lifecycle: configure → activate(flange, delta6) captures X^F_0 (and uses it
/// as X_d until a target arrives) → step → deactivate (hold). Faults latch as
/// in leader.hpp. When the input says the target is stale (watchdog), the
/// previous fresh target is held and target_held is reported.

#include <cstddef>
#include <cstdint>

#include "control/pid.hpp"
#include "control/types.hpp"

namespace d6 {
namespace control {

/// Paper units → SI factor for kp, ki, kd (mm → m, mrad → rad).
constexpr double kFollowerGainToSi = 1e-3;

/// What the impedance damping acts on (README.md, "Damping").
enum class DampingOn : std::uint8_t {
  Velocity = 0,  ///< B·Ẋ: the TCP velocity (eq. 5), default
  VelocityError  ///< B·(Ẋ − Ẋ_d): the pose-error rate
};
/// "velocity" / "velocity_error".
const char *damping_on_name(DampingOn d);

/// All follower parameters. Defaults: paper Table II where it gives a value.
struct FollowerParams {
  /// K^F: N/m (x y z), N·m/rad (roll pitch yaw), ≥ 0.
  Vec6 stiffness = vec6(300.0, 300.0, 500.0, 2.4, 2.4, 1.2);
  /// B^F: N·s/m, N·m·s/rad, ≥ 0.
  Vec6 damping = vec6(2.0, 2.0, 3.0, 0.2, 0.2, 0.1);
  /// τ_v of the velocity low-pass, s, ≥ 0.
  double tau_v_s = 0.03;
  /// What B acts on: the TCP velocity (eq. 5, default) or the pose-error rate.
  DampingOn damping_on = DampingOn::Velocity;
  /// kp per step: mm/N (x y z), mrad/(N·m) (roll pitch yaw), ≥ 0.
  Vec6 kp = vec6(0.1, 0.1, 0.25, 20.0, 20.0, 40.0);
  /// ki per step on ∫W_err dt: mm/(N·s), mrad/(N·m·s), ≥ 0.
  Vec6 ki = vec6(0.01, 0.01, 0.02, 5.0, 5.0, 10.0);
  /// kd per step on dW_err/dt: mm·s/N, mrad·s/(N·m), ≥ 0 (not in the paper: 0).
  Vec6 kd = Vec6::Zero();
  /// Alternative reading of ki: false (default) integrates the wrench error
  /// over time (I = ∫W_err dt, ki in mm/(N·s)); true sums it per step
  /// (I = ΣW_err, ki in mm/N per step, i.e. ki·rate_hz on the time integral).
  /// The per-step reading tracks faster but rings in rotational contact
  /// (README.md, "Units of kp and ki").
  bool ki_per_step = false;
  /// Nominal loop rate f^F_impd, Hz (> 0); used only when ki_per_step.
  double rate_hz = 150.0;
  /// Output limit: largest increment per step, m (x y z) and rad (roll pitch yaw), > 0.
  /// At 150 Hz the defaults allow 0.45 m/s and 3 rad/s.
  Vec6 max_step = vec6(3e-3, 3e-3, 3e-3, 0.02, 0.02, 0.02);
  /// Anti-windup: largest |ki·I| per step, m and rad, ≥ 0.
  Vec6 integral_limit = vec6(1e-3, 1e-3, 1e-3, 0.01, 0.01, 0.01);
  /// Contact detection for the integral: in contact when some |W_i| reaches
  /// contact_wrench_i, N (x y z) and N·m (roll pitch yaw); out of contact when
  /// every |W_i| is below half of it. ≥ 0; all zero: always integrate.
  /// 0.5 N ≈ 40 encoder counts of Delta6 force, above its noise, below any
  /// regulated contact force; 0.02 N·m ≈ 5 % of the Delta6's torque range.
  Vec6 contact_wrench = vec6(0.5, 0.5, 0.5, 0.02, 0.02, 0.02);
  /// Measured wrenches beyond this per-axis magnitude are faults: N, N·m.
  Vec6 max_input_wrench = vec6(60.0, 60.0, 60.0, 2.0, 2.0, 2.0);
  /// Target positions farther than this from the current TCP are faults, m (> 0).
  double max_target_distance_m = 1.0;
  double dt_max_s = 0.1;  ///< largest accepted step, s (> 0)

  /// Ok, or the first offending field: "stiffness[i]", "damping[i]", "tau_v_s",
  /// "kp[i]", "ki[i]", "kd[i]", "max_step[i]", "integral_limit[i]",
  /// "contact_wrench[i]", "max_input_wrench[i]", "max_target_distance_m", "dt_max_s",
  /// "rate_hz", "damping_on".
  ParamError validate() const;
};

/// Inputs of one follower step (all measured, latest samples).
struct FollowerInput {
  FrameState flange;               ///< ᴳχ^F_M: measured flange state (arm)
  FrameState delta6;               ///< ᴹχ^F_T: measured Delta6 state (d6_fk of θ)
  Vec6 wrench = Vec6::Zero();      ///< ᵀW^F: measured Delta6 external wrench, TCP frame
  Vec6 tcp_target = Vec6::Zero();  ///< X^F_d in G (coupling.hpp: follower_target())
  /// False when the watchdog says the teleop stream is stale: hold the last
  /// fresh target. Before the first fresh target the target is X^F_0.
  bool target_fresh = true;
  /// FollowerCommand::seq of the newest command the reported flange state
  /// already contains (an arm that reports its commanded pose knows it);
  /// 0 = unknown: eq. 6 uses the report as it is.
  std::uint64_t flange_command_seq = 0;
};

/// Output of one follower step.
struct FollowerCommand {
  /// ᴳχ̂^F_M: next-tick flange target pose (eq. 6); twist = the measured TCP
  /// twist transported to the flange (no feed-forward of Δ), accel 0.
  FrameState flange;
  Vec6 delta6_target = Vec6::Zero();     ///< ᴹX̂^F_T
  Vec6 tcp_pose = Vec6::Zero();          ///< X^F: measured TCP pose in G
  Vec6 tcp_target = Vec6::Zero();        ///< X^F_d actually used (held when stale)
  Vec6 pose_error = Vec6::Zero();        ///< e_p (m, rad; TCP frame)
  Vec6 velocity_error = Vec6::Zero();    ///< ĕ_v (m/s, rad/s): filtered TCP velocity or error rate (damping_on)
  Vec6 wrench_reference = Vec6::Zero();  ///< W^F_d
  Vec6 wrench_error = Vec6::Zero();      ///< W_err = W − W_d
  Vec6 increment = Vec6::Zero();         ///< Δ (m, rad; TCP frame) after limits
  Vec6 wrench_external = Vec6::Zero();   ///< W^F_ext (= measured W) to stream to the leader
  unsigned saturated_mask = 0;           ///< bit i: axis i hit max_step
  /// Sequence number of this command (1, 2, … over the controller's life; send
  /// it with the command so the arm's state can report it back).
  std::uint64_t seq = 0;
  Vec6 flange_base = Vec6::Zero();       ///< ᴳX_M used in eq. 6 (report ⊕ outstanding increments)
  bool flange_rebased = false;           ///< the report predated the last command
  bool in_contact = false;               ///< contact state gating the integral
  bool target_held = false;              ///< stale target: holding the last fresh one
  Fault fault = Fault::None;             ///< latched fault; command is the held safe one
  bool ok() const { return fault == Fault::None; }
};

class FollowerController {
 public:
  ParamError configure(const FollowerParams &p);
  /// Captures X^F_0 = flange ⊕ delta6, resets the velocity filter, the PID
  /// and the held target (= X^F_0). Returns false if not configured or not finite.
  bool activate(const FrameState &flange_measured, const FrameState &delta6_measured);
  const FollowerCommand &step(const FollowerInput &in, double dt_s);
  /// Active → Inactive; the last commanded flange pose with zero twist.
  const FollowerCommand &deactivate();

  Lifecycle state() const { return state_; }
  Fault fault() const { return last_.fault; }
  const Vec6 &tcp_pose_0() const { return tcp_pose_0_; }
  const FollowerParams &params() const { return params_; }
  const FollowerCommand &last() const { return last_; }
  /// The PID gains in SI as configured (kp in m/N and rad/(N·m), ...).
  const PidParams &pid_params_si() const { return pid_.params(); }
  /// The PID's integral I = ∫W_err dt (zero out of contact).
  const Vec6 &pid_integral() const { return pid_.integral(); }

 private:
  void hold_with(Fault f);

  FollowerParams params_{};
  Lifecycle state_ = Lifecycle::Unconfigured;
  Pid6 pid_{};
  LowPass6 vel_filter_{};
  Vec6 tcp_pose_0_ = Vec6::Zero();
  Vec6 held_target_ = Vec6::Zero();
  Vec6 prev_pose_error_ = Vec6::Zero();
  Vec6 prev_tcp_pose_ = Vec6::Zero();
  bool have_prev_error_ = false;
  bool in_contact_ = false;
  /// The last kHistory commands sent (seq, flange pose), ring indexed by seq.
  static constexpr std::size_t kHistory = 32;
  struct Sent {
    std::uint64_t seq = 0;
    Vec6 pose = Vec6::Zero();
  };
  Sent history_[kHistory]{};
  std::uint64_t seq_ = 0;
  FollowerCommand last_{};
};

}  // namespace control
}  // namespace d6
