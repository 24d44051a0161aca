#pragma once
/// @file pid.hpp
/// First-order low-pass and a 6-D PID with anti-windup and output limits,
/// building blocks of the follower impedance loop. SI units throughout; the
/// caller chooses what "output per error" means (follower.hpp: m and rad of
/// incremental pose per N and N·m of wrench error).

#include "control/types.hpp"

namespace d6 {
namespace control {

/// y ← y + α·(x − y), α = dt/(τ + dt): the backward-Euler discretisation of
/// τ·ẏ + y = x. τ = 0 passes the input through. The first sample after
/// reset() initialises y = x.
class LowPass6 {
 public:
  explicit LowPass6(double tau_s = 0.0) : tau_s_(tau_s) {}
  void set_tau(double tau_s) { tau_s_ = tau_s; }
  double tau() const { return tau_s_; }
  void reset() {
    primed_ = false;
    y_.setZero();
  }
  const Vec6 &step(const Vec6 &x, double dt_s);
  const Vec6 &value() const { return y_; }

 private:
  double tau_s_;
  Vec6 y_ = Vec6::Zero();
  bool primed_ = false;
};

/// PID parameters, SI (output unit per error unit, per step).
struct PidParams {
  Vec6 kp = Vec6::Zero();                     ///< proportional gain, ≥ 0
  Vec6 ki = Vec6::Zero();                     ///< integral gain (on ∫e dt), ≥ 0
  Vec6 kd = Vec6::Zero();                     ///< derivative gain (on de/dt), ≥ 0
  Vec6 output_limit = Vec6::Constant(1.0);    ///< |u_i| ≤ output_limit_i, > 0
  Vec6 integral_limit = Vec6::Constant(1.0);  ///< |ki_i·I_i| ≤ integral_limit_i, ≥ 0
  double derivative_tau_s = 0.0;              ///< low-pass on the derivative, s, ≥ 0

  /// Ok, or "kp[i]", "ki[i]", "kd[i]", "output_limit[i]", "integral_limit[i]", "derivative_tau_s".
  ParamError validate() const;
};

/// u = kp⊙e + ki⊙I + kd⊙D, I = ∫e dt, D = low-passed de/dt (0 on the first step).
/// Anti-windup, per axis: (a) the integral term is clamped to ±integral_limit;
/// (b) conditional integration: the integrator winds only up to the point where
/// the output reaches ±output_limit, never beyond, and always accepts error that
/// drives the output back out of saturation. Finally u is clamped to ±output_limit.
class Pid6 {
 public:
  ParamError configure(const PidParams &p);
  void reset();
  /// One step; `saturated_mask` (may be null) gets bit i set when axis i was clamped.
  /// With integrate = false the integral is held (conditional integration by the caller).
  const Vec6 &step(const Vec6 &error, double dt_s, unsigned *saturated_mask = nullptr,
                   bool integrate = true);
  /// I ← 0 (the proportional and derivative state are kept).
  void clear_integral() { integral_.setZero(); }

  const Vec6 &output() const { return u_; }
  const Vec6 &integral() const { return integral_; }  ///< I = ∫e dt (error unit · s)
  const PidParams &params() const { return params_; }

 private:
  PidParams params_{};
  Vec6 integral_ = Vec6::Zero();
  Vec6 prev_error_ = Vec6::Zero();
  Vec6 u_ = Vec6::Zero();
  LowPass6 dfilt_{};
  bool primed_ = false;
};

}  // namespace control
}  // namespace d6
