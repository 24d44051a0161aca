#pragma once
/// @file analysis.hpp
/// Signal analysis for the experiments: first-harmonic (lock-in) estimation of
/// gain and phase at a known frequency, −3 dB bandwidth by interpolation, and
/// phase → delay.
#include <complex>
#include <cstdint>
#include <vector>

#include "d6sim/output.hpp"

namespace d6sim {

/// Complex amplitude of the component of y at f_hz: (2/N)·Σ y·e^{−jωt} over
/// the samples (t, y); use a whole number of periods.
std::complex<double> first_harmonic(const std::vector<double> &t_s, const std::vector<double> &y, double f_hz);

struct BodePoint {
  double f_hz = 0;
  double gain_db = 0;
  double phase_deg = 0;  ///< unwrapped across the sweep, lag negative
};

/// The Bode point of a complex gain H (output over input) at f_hz: 20·log10|H|
/// and arg H in degrees, on (−180°, 180°].
BodePoint bode_point(double f_hz, std::complex<double> H);

/// Unwraps phase_deg in place along increasing frequency: the first point is
/// put on the branch (−180°, 180°] (a lag under 180°, or a small lead, stays
/// as it is), each next point on the branch within 180° of the one before
/// (a step of exactly −180° is taken as a lag). Right when the phase moves by
/// less than 180° between neighbouring frequencies.
void unwrap_phase(std::vector<BodePoint> &pts);
/// Linear interpolation of gain/phase at f (clamped to the measured range).
double interp_gain_db(const std::vector<BodePoint> &pts, double f_hz);
double interp_phase_deg(const std::vector<BodePoint> &pts, double f_hz);
/// The delay (s) that the unwrapped phase at f_hz stands for: −phase/(360·f)
/// (a lag is a positive delay); NaN for f_hz <= 0 or no points.
double delay_s_from_phase(const std::vector<BodePoint> &pts, double f_hz);
/// The lowest frequency at which the gain falls below g_ref − 3 dB (g_ref: the
/// gain of the first point), by linear interpolation in log f; −1 if never.
double bandwidth_3db_hz(const std::vector<BodePoint> &pts);

/// A closed time interval [a, b] (s).
struct TimeWindow {
  double a, b;
};

/// The bilateral metrics of `d6sim experiment bilateral` (and of `d6-log
/// metrics` on a recorded multi-process run), accumulated online:
/// - E_sum = ∫ (P_hand + P_env) dt: the hand's power into the leader TCP plus
///   the plate's power into the follower TCP (passivity: E_sum ≥ 0);
/// - contact samples: the plate's normal force above 0.5 N for at least 0.3 s;
///   over them the mean of −F^F_ext,z (the follower Delta6's contact force) and
///   the RMSE of F^F_ext,z + W^L_z (the leader Delta6's hand force mirrored);
/// - the standard deviation of F^F_ext,z in each drag window, and the ratio
///   last/first (oscillation growth).
class BilateralScore {
 public:
  explicit BilateralScore(std::vector<TimeWindow> drag_windows_s);
  /// One step of dt_s with the hand's and the plate's power (W).
  void add_power(double p_hand_w, double p_env_w, double dt_s);
  /// One force sample at t_s (increasing): F^F_ext,z and W^L_z as the two
  /// Delta6 measure them (N), the plate's normal force on the follower (N).
  void add_force(double t_s, double fext_z_n, double wl_z_n, double contact_n);
  double energy_j() const { return e_; }
  /// E_sum_min_j, E_sum_final_j, E_hand_in_j, P_sum_avg_w, contact_force_mean_n,
  /// force_tracking_rmse_n, contact_samples, drag_force_osc_std_n, osc_growth_ratio.
  void write(Metrics &m) const;

 private:
  struct Osc {
    double mu = 0, m2 = 0;
    int k = 0;
  };
  std::vector<TimeWindow> drags_;
  std::vector<Osc> osc_;
  double e_ = 0, emin_ = 0, ein_ = 0;
  double t_last_ = 0;
  bool any_ = false;
  double sum_ = 0, se_ = 0;
  int64_t n_ = 0;
  double in_contact_since_ = -1;
};

}  // namespace d6sim
