#include "world/arm_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace d6sim {

static void require(bool ok, const std::string &what) {
  if (!ok) throw std::invalid_argument(what);
}

void validate(const ArmProfile &p) {
  auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(pos(p.f_c_hz), "arm " + p.name + ": f_c_hz must be > 0");
  require(std::isfinite(p.delay_s) && p.delay_s >= 0.0, "arm " + p.name + ": delay_s must be >= 0");
  require(pos(p.bandwidth_hz), "arm " + p.name + ": bandwidth_hz must be > 0");
  require(pos(p.damping_ratio), "arm " + p.name + ": damping_ratio must be > 0");
  require(pos(p.v_max_mps), "arm " + p.name + ": v_max_mps must be > 0");
  require(pos(p.a_max_mps2), "arm " + p.name + ": a_max_mps2 must be > 0");
  require(pos(p.w_max_radps), "arm " + p.name + ": w_max_radps must be > 0");
  require(pos(p.alpha_max_radps2), "arm " + p.name + ": alpha_max_radps2 must be > 0");
}

ArmServo::ArmServo(const ArmProfile &profile, const Vec6 &pose0)
    : prof_(profile), pose_(pose0), vel_(Vec6::Zero()), ref_(pose0), latest_cmd_(pose0), sampled_cmd_(pose0) {
  validate(prof_);
  period_ns_ = static_cast<int64_t>(std::llround(1e9 / prof_.f_c_hz));
  delay_ns_ = static_cast<int64_t>(std::llround(prof_.delay_s * 1e9));
}

bool ArmServo::command(const Vec6 &pose, uint64_t seq) {
  if (!pose.allFinite()) return false;
  latest_cmd_ = pose;
  latest_seq_ = seq;
  return true;
}

void ArmServo::step(int64_t t_ns, double dt_s) {
  // Sample the held command at f_c; each sample reaches the servo after the delay.
  while (next_sample_ns_ <= t_ns) {
    fifo_.push_back({next_sample_ns_ + delay_ns_, latest_cmd_});
    sampled_cmd_ = latest_cmd_;
    sampled_seq_ = latest_seq_;
    next_sample_ns_ += period_ns_;
    ++sampled_;
  }
  while (!fifo_.empty() && fifo_.front().release_ns <= t_ns) {
    ref_ = fifo_.front().pose;
    fifo_.pop_front();
  }
  const double wn = 2.0 * M_PI * prof_.bandwidth_hz;
  const double z = prof_.damping_ratio;
  for (int i = 0; i < 6; ++i) {
    const bool lin = i < 3;
    const double amax = lin ? prof_.a_max_mps2 : prof_.alpha_max_radps2;
    const double vmax = lin ? prof_.v_max_mps : prof_.w_max_radps;
    // Exact-enough semi-implicit integration of a'' = wn²(r − x) − 2ζwn·x'.
    double acc = wn * wn * (ref_[i] - pose_[i]) - 2.0 * z * wn * vel_[i];
    acc = std::clamp(acc, -amax, amax);
    double v = vel_[i] + acc * dt_s;
    v = std::clamp(v, -vmax, vmax);
    pose_[i] += v * dt_s;
    vel_[i] = v;
  }
}

}  // namespace d6sim
