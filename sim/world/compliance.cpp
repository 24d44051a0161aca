#include "world/compliance.hpp"

#include <cmath>
#include <stdexcept>

#include "can/d6_can_phys.h"
#include "d6fix/d6fix.h"
#include "d6fix/d6fix_params.h"

namespace d6sim {

SpringState spring_state(const d6_params_t &p, const double rel_pose[6]) {
  SpringState s;
  s.status = d6_ik(&p, rel_pose, s.theta_rad);
  if (s.status != D6_OK) return s;
  double w[6];
  s.status = d6_wrench(&p, s.theta_rad, w, nullptr);
  if (s.status != D6_OK) return s;
  for (int i = 0; i < 6; ++i) s.wrench_tcp[i] = w[i];
  return s;
}

Vec6 neutral_pose(const d6_params_t &p) {
  double pose[6];
  if (d6_neutral_pose(&p, pose) != D6_OK) throw std::runtime_error("delta6: no neutral pose (FK(0) failed)");
  Vec6 v;
  for (int i = 0; i < 6; ++i) v[i] = pose[i];
  return v;
}

Encoders::Encoders(const d6_params_t &p, double noise_counts, uint32_t seed)
    : p_(p), noise_(noise_counts), rng_(seed) {
  if (!std::isfinite(noise_counts) || noise_counts < 0.0)
    throw std::invalid_argument("delta6.encoder_noise_counts must be >= 0");
}

void Encoders::counts(const double theta_rad[D6_JOINTS], int32_t out[D6_JOINTS]) {
  constexpr double kPerTurn = 16384.0;  // the physical 14-bit encoder
  for (int i = 0; i < D6_JOINTS; ++i) {
    double c = p_.joint_sign[i] * theta_rad[i] / (2.0 * M_PI) * kPerTurn;
    if (noise_ > 0.0) c += noise_ * gauss_(rng_);
    long q = std::lround(c);
    // The raw angle wraps every turn; the firmware's difference is signed 14-bit.
    q = ((q % 16384) + 16384) % 16384;
    if (q >= 8192) q -= 16384;
    out[i] = static_cast<int32_t>(q);
  }
}

WrenchSample DoubleModelPipeline::process(int64_t t_ns, const int32_t counts[D6_JOINTS]) {
  WrenchSample s;
  s.t_ns = t_ns;
  double theta[D6_JOINTS], w[6], pose[6];
  d6_theta_from_counts(&p_, counts, theta);
  const d6_status_t st = d6_wrench(&p_, theta, w, pose);
  s.status = st;
  s.valid = st == D6_OK;
  if (s.valid) {
    for (int i = 0; i < 6; ++i) {
      s.wrench_tcp[i] = w[i];
      s.pose_rel[i] = pose[i];
    }
  }
  return s;
}

struct FixedPointPipeline::Impl {
  d6fix_params_t fp;
  uint16_t zero[D6FIX_JOINTS];
};

FixedPointPipeline::FixedPointPipeline(const d6_params_t &p, bool wire) : impl_(std::make_shared<Impl>()), wire_(wire) {
  if (d6fix_params_from_d6(&p, &impl_->fp) != D6FIX_OK)
    throw std::invalid_argument("delta6.sensing=fixed: parameters outside the fixed-point bounds");
  // Zero offsets as stored at the neutral pose: arbitrary magnet placements.
  const uint16_t z[D6FIX_JOINTS] = {1234, 15000, 8191, 42, 9000, 16383};
  for (int i = 0; i < D6FIX_JOINTS; ++i) impl_->zero[i] = z[i];
}

WrenchSample FixedPointPipeline::process(int64_t t_ns, const int32_t counts[D6_JOINTS]) {
  WrenchSample s;
  s.t_ns = t_ns;
  uint16_t raw[D6FIX_JOINTS];
  for (int i = 0; i < D6FIX_JOINTS; ++i)
    raw[i] = static_cast<uint16_t>((static_cast<int32_t>(impl_->zero[i]) + counts[i] + 16384 * 2) % 16384);
  d6fix_state_t st;
  const d6fix_status_t r = d6fix_update(&impl_->fp, raw, impl_->zero, &st);
  s.status = r;
  s.valid = r == D6FIX_OK;
  if (!s.valid) return s;
  if (wire_) {
    d6fix_wire_t w;
    d6fix_to_wire(&st, &w);
    for (int i = 0; i < 3; ++i) {
      s.pose_rel[i] = D6_CAN_POSITION_M_PER_LSB * w.pos_lsb[i] + (i == 2 ? D6_CAN_POSITION_Z_OFFSET_M : 0.0);
      s.pose_rel[3 + i] = D6_CAN_ORIENTATION_RAD_PER_LSB * w.rpy_lsb[i];
      s.wrench_tcp[i] = D6_CAN_FORCE_N_PER_LSB * w.force_lsb[i];
      s.wrench_tcp[3 + i] = D6_CAN_MOMENT_NM_PER_LSB * w.moment_lsb[i];
    }
    s.valid = w.sat_mask == 0;
    return s;
  }
  for (int i = 0; i < 3; ++i) {
    s.pose_rel[i] = d6fix_mm_to_m(st.pos_mm[i]);
    s.pose_rel[3 + i] = d6fix_bam_to_rad(st.rpy[i]);
    s.wrench_tcp[i] = d6fix_n_to_n(st.force_n[i]);
    s.wrench_tcp[3 + i] = d6fix_nm_to_nm(st.moment_nm[i]);
  }
  return s;
}

std::unique_ptr<SensingPipeline> make_sensing(const std::string &name, const d6_params_t &p) {
  if (name == "double") return std::make_unique<DoubleModelPipeline>(p);
  if (name == "fixed") return std::make_unique<FixedPointPipeline>(p, false);
  if (name == "fixed-wire") return std::make_unique<FixedPointPipeline>(p, true);
  throw std::invalid_argument("delta6.sensing: unknown pipeline '" + name + "' (known: double, fixed, fixed-wire)");
}

}  // namespace d6sim
