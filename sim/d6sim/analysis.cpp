#include "d6sim/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace d6sim {

std::complex<double> first_harmonic(const std::vector<double> &t, const std::vector<double> &y, double f) {
  std::complex<double> acc(0.0, 0.0);
  const size_t n = std::min(t.size(), y.size());
  if (n == 0) return acc;
  const double w = 2.0 * M_PI * f;
  double mean = 0.0;
  for (size_t i = 0; i < n; ++i) mean += y[i];
  mean /= static_cast<double>(n);
  for (size_t i = 0; i < n; ++i) acc += (y[i] - mean) * std::exp(std::complex<double>(0.0, -w * t[i]));
  return acc * (2.0 / static_cast<double>(n));
}

BodePoint bode_point(double f_hz, std::complex<double> H) {
  return {f_hz, 20.0 * std::log10(std::abs(H)), std::arg(H) * 180.0 / M_PI};
}

void unwrap_phase(std::vector<BodePoint> &pts) {
  for (size_t i = 0; i < pts.size(); ++i) {
    double p = pts[i].phase_deg;
    if (i == 0) {
      while (p > 180.0) p -= 360.0;
      while (p <= -180.0) p += 360.0;
    } else {
      const double prev = pts[i - 1].phase_deg;
      while (p - prev > 180.0) p -= 360.0;
      while (p - prev <= -180.0) p += 360.0;
    }
    pts[i].phase_deg = p;
  }
}

static double interp(const std::vector<BodePoint> &pts, double f, bool gain) {
  if (pts.empty()) return NAN;
  auto val = [&](const BodePoint &b) { return gain ? b.gain_db : b.phase_deg; };
  if (f <= pts.front().f_hz) return val(pts.front());
  for (size_t i = 1; i < pts.size(); ++i) {
    if (f <= pts[i].f_hz) {
      const double a = (std::log(f) - std::log(pts[i - 1].f_hz)) / (std::log(pts[i].f_hz) - std::log(pts[i - 1].f_hz));
      return (1 - a) * val(pts[i - 1]) + a * val(pts[i]);
    }
  }
  return val(pts.back());
}

double interp_gain_db(const std::vector<BodePoint> &pts, double f) { return interp(pts, f, true); }
double interp_phase_deg(const std::vector<BodePoint> &pts, double f) { return interp(pts, f, false); }

double delay_s_from_phase(const std::vector<BodePoint> &pts, double f) {
  if (pts.empty() || !(f > 0)) return NAN;
  return -interp_phase_deg(pts, f) / (360.0 * f);
}

double bandwidth_3db_hz(const std::vector<BodePoint> &pts) {
  if (pts.size() < 2) return -1.0;
  const double g = pts.front().gain_db - 3.0;
  for (size_t i = 1; i < pts.size(); ++i) {
    if (pts[i].gain_db < g) {
      const double a = (pts[i - 1].gain_db - g) / (pts[i - 1].gain_db - pts[i].gain_db);
      return std::exp((1 - a) * std::log(pts[i - 1].f_hz) + a * std::log(pts[i].f_hz));
    }
  }
  return -1.0;
}

}  // namespace d6sim

namespace d6sim {

BilateralScore::BilateralScore(std::vector<TimeWindow> drag_windows_s)
    : drags_(std::move(drag_windows_s)), osc_(drags_.size()) {}

void BilateralScore::add_power(double p_hand_w, double p_env_w, double dt_s) {
  e_ += (p_hand_w + p_env_w) * dt_s;
  ein_ += p_hand_w * dt_s;
  emin_ = std::min(emin_, e_);
}

void BilateralScore::add_force(double t_s, double fext_z_n, double wl_z_n, double contact_n) {
  t_last_ = t_s;
  any_ = true;
  if (contact_n > 0.5) {
    if (in_contact_since_ < 0) in_contact_since_ = t_s;
    if (t_s - in_contact_since_ >= 0.3) {
      sum_ += -fext_z_n;
      se_ += (fext_z_n + wl_z_n) * (fext_z_n + wl_z_n);  // F^F_ext vs −W^L (hand) along z
      ++n_;
    }
  } else {
    in_contact_since_ = -1;
  }
  for (size_t i = 0; i < drags_.size(); ++i)
    if (t_s >= drags_[i].a && t_s <= drags_[i].b) {
      osc_[i].mu += fext_z_n;
      osc_[i].m2 += fext_z_n * fext_z_n;
      ++osc_[i].k;
    }
}

void BilateralScore::write(Metrics &m) const {
  std::vector<double> osc;
  for (const Osc &o : osc_) {
    if (o.k > 1) {
      const double mu = o.mu / o.k;
      osc.push_back(std::sqrt(std::max(0.0, o.m2 / o.k - mu * mu)));
    }
  }
  m.num("E_sum_min_j", emin_);
  m.num("E_sum_final_j", e_);
  m.num("E_hand_in_j", ein_);
  m.num("P_sum_avg_w", any_ && t_last_ > 0 ? e_ / t_last_ : NAN);
  m.num("contact_force_mean_n", n_ ? sum_ / static_cast<double>(n_) : NAN);
  m.num("force_tracking_rmse_n", n_ ? std::sqrt(se_ / static_cast<double>(n_)) : NAN);
  m.num("contact_samples", static_cast<double>(n_));
  m.arr("drag_force_osc_std_n", osc);
  m.num("osc_growth_ratio", osc.size() >= 2 && osc.front() > 0 ? osc.back() / osc.front() : NAN);
}

}  // namespace d6sim
