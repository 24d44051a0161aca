#pragma once
/// @file analysis.hpp
/// Signal analysis for the experiments: first-harmonic (lock-in) estimation of
/// gain and phase at a known frequency, −3 dB bandwidth by interpolation, and
/// phase → delay.
#include <complex>
#include <vector>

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

}  // namespace d6sim
