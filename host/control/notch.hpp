#pragma once
/// @file notch.hpp
/// 6-D biquad notch filter (paper Sec. IV-B, "BNF"): one RBJ-form notch per
/// wrench axis (Bristow-Johnson, Audio EQ Cookbook) with a per-axis depth that
/// blends the raw input back in:
///
///   ω0 = 2π·f0_i / f_s,   η = sin ω0 / (2·κ_i),
///   H°(z) = (1 − 2cos ω0·z⁻¹ + z⁻²) / ((1+η) − 2cos ω0·z⁻¹ + (1−η)·z⁻²),
///   υ = (1 − λ) ⊙ ϖ + λ ⊙ υ°,
///
/// so λ_i = 0 bypasses axis i, λ_i = 1 is the full notch (zero gain at f0),
/// and the gain at f0 is exactly 1 − λ_i. DC and Nyquist gains are 1.
/// The coefficients are designed for the nominal sample rate f_s (the loop
/// rate f_admt), not for each step's dt.

#include <array>

#include "control/types.hpp"

namespace d6 {
namespace control {

/// Parameters of the 6-D notch. Defaults: paper Table II (all axes).
struct NotchParams {
  double sample_rate_hz = 150.0;       ///< f_s = f^L_admt, Hz (> 0)
  Vec6 f0_hz = Vec6::Constant(1.0);    ///< notch centre f0 per axis, Hz, 0 < f0 < f_s/2
  Vec6 kappa = Vec6::Constant(1.2);    ///< sharpness κ per axis (RBJ Q), > 0
  Vec6 lambda = Vec6::Constant(0.27);  ///< depth λ per axis, in [0, 1]

  /// Ok, or the offending field ("sample_rate_hz", "f0_hz[i]", "kappa[i]", "lambda[i]").
  ParamError validate() const;
};

/// Normalised biquad coefficients (a0 = 1) of one axis.
struct BiquadCoeffs {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
};

/// RBJ notch coefficients for centre f0_hz, sharpness kappa at sample_rate_hz.
BiquadCoeffs rbj_notch(double f0_hz, double kappa, double sample_rate_hz);

/// The 6-D notch filter. Pure: state in the object, no I/O.
class Notch6 {
 public:
  /// Validates and designs the six biquads; resets the state. On error the
  /// filter keeps its previous configuration.
  ParamError configure(const NotchParams &p);
  /// Clears the state; the next input primes it to its DC steady state, so a
  /// constant input passes unchanged from the first sample (no start transient).
  void reset();
  /// One sample: raw ϖ → blended υ. Non-finite inputs are the caller's
  /// business (controllers check before filtering).
  Vec6 step(const Vec6 &raw);

  const NotchParams &params() const { return params_; }
  const BiquadCoeffs &coeffs(int axis) const { return coeffs_[static_cast<std::size_t>(axis)]; }
  /// Theoretical magnitude |1 − λ + λ·H°(e^{jω})| of axis i at f_hz.
  double gain(int axis, double f_hz) const;

 private:
  NotchParams params_{};
  std::array<BiquadCoeffs, 6> coeffs_{};
  Vec6 s1_ = Vec6::Zero(), s2_ = Vec6::Zero();  // transposed direct form II state
  bool primed_ = false;
};

}  // namespace control
}  // namespace d6
