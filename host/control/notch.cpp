#include "control/notch.hpp"

#include <cmath>
#include <complex>

namespace d6 {
namespace control {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

ParamError NotchParams::validate() const {
  ParamError e = detail::check_positive("sample_rate_hz", sample_rate_hz);
  if (!e.ok()) return e;
  for (int i = 0; i < 6; ++i) {
    if (!(std::isfinite(f0_hz[i]) && f0_hz[i] > 0.0 && f0_hz[i] < 0.5 * sample_rate_hz))
      return ParamError::bad("f0_hz[" + std::to_string(i) + "]",
                             "must be in (0, sample_rate_hz/2)");
  }
  e = detail::check_positive("kappa", kappa);
  if (!e.ok()) return e;
  return detail::check_range("lambda", lambda, 0.0, 1.0);
}

BiquadCoeffs rbj_notch(double f0_hz, double kappa, double sample_rate_hz) {
  const double w0 = 2.0 * kPi * f0_hz / sample_rate_hz;
  const double c = std::cos(w0);
  const double eta = std::sin(w0) / (2.0 * kappa);
  const double a0 = 1.0 + eta;
  BiquadCoeffs k;
  k.b0 = 1.0 / a0;
  k.b1 = -2.0 * c / a0;
  k.b2 = 1.0 / a0;
  k.a1 = -2.0 * c / a0;
  k.a2 = (1.0 - eta) / a0;
  return k;
}

ParamError Notch6::configure(const NotchParams &p) {
  ParamError e = p.validate();
  if (!e.ok()) return e;
  params_ = p;
  for (int i = 0; i < 6; ++i)
    coeffs_[static_cast<std::size_t>(i)] = rbj_notch(p.f0_hz[i], p.kappa[i], p.sample_rate_hz);
  reset();
  return e;
}

void Notch6::reset() {
  s1_.setZero();
  s2_.setZero();
  primed_ = false;
}

Vec6 Notch6::step(const Vec6 &raw) {
  Vec6 out;
  for (int i = 0; i < 6; ++i) {
    const BiquadCoeffs &k = coeffs_[static_cast<std::size_t>(i)];
    const double x = raw[i];
    if (!primed_) {  // DC steady state for x: y = x, s1 = s2 = (1 − b0)·x
      s1_[i] = (1.0 - k.b0) * x;
      s2_[i] = (k.b2 - k.a2) * x;
    }
    const double y = k.b0 * x + s1_[i];
    s1_[i] = k.b1 * x - k.a1 * y + s2_[i];
    s2_[i] = k.b2 * x - k.a2 * y;
    const double lam = params_.lambda[i];
    out[i] = (1.0 - lam) * x + lam * y;
  }
  primed_ = true;
  return out;
}

double Notch6::gain(int axis, double f_hz) const {
  const BiquadCoeffs &k = coeffs_[static_cast<std::size_t>(axis)];
  const double w = 2.0 * kPi * f_hz / params_.sample_rate_hz;
  const std::complex<double> z1 = std::polar(1.0, -w), z2 = z1 * z1;
  const std::complex<double> h = (k.b0 + k.b1 * z1 + k.b2 * z2) / (1.0 + k.a1 * z1 + k.a2 * z2);
  const double lam = params_.lambda[axis];
  return std::abs((1.0 - lam) + lam * h);
}

}  // namespace control
}  // namespace d6
