#include "arm/fr3_driver.hpp"

#include <chrono>

extern "C" {
#include "se3/se3.h"
}

namespace d6::arm {

namespace {
int64_t mono_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
Eigen::Isometry3d iso_from_pose(const Vec6 &x) {
  double pose[6];
  for (int i = 0; i < 6; ++i) pose[i] = x[i];
  se3_tf_t T;
  se3_tf_from_pose(pose, &T);
  Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) I.linear()(r, c) = T.R[r][c];
    I.translation()[r] = T.p_m[r];
  }
  return I;
}
Vec6 pose_from_iso(const Eigen::Isometry3d &I) {
  se3_tf_t T;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.R[r][c] = I.linear()(r, c);
    T.p_m[r] = I.translation()[r];
  }
  double pose[6];
  se3_pose_from_tf(&T, pose);
  Vec6 v;
  for (int i = 0; i < 6; ++i) v[i] = pose[i];
  return v;
}
}  // namespace

Fr3Driver::Fr3Driver(const Fr3DriverParams &p) : p_(p) {
  if (p.port < 1 || p.port > 65535) throw std::invalid_argument("port out of range");
  if (!(p.limit_fraction > 0 && p.limit_fraction <= 0.9)) throw std::invalid_argument("limit_fraction not in (0, 0.9]");
}

Fr3Driver::~Fr3Driver() { stop_loop(); }

void Fr3Driver::set_fault(int32_t code, const std::string &text) {
  std::lock_guard<std::mutex> g(mu_);
  status_.fault_code = code;
  status_.fault_text = text;
  if (code == kFaultLinkError || code == kFaultNotConnected) status_.connected = false;
}

void Fr3Driver::stop_loop() {
  run_ = false;
  if (thread_.joinable()) thread_.join();
}

bool Fr3Driver::connect() {
  stop_loop();
  fr3::ClientParams cp;
  cp.host = p_.host;
  cp.port = static_cast<uint16_t>(p_.port);
  cp.timeout_ms = p_.timeout_ms;
  fr3::Status s = client_.connect(cp);
  if (!s.ok) {
    set_fault(kFaultNotConnected, "fr3: " + s.error);
    return false;
  }
  motion_ = std::make_unique<fr3::Fr3Motion>(client_, fr3::scaled(fr3::fr3_cartesian_limits(), p_.limit_fraction),
                                             p_.budget_us);
  s = motion_->begin(p_.timeout_ms);
  if (!s.ok) {
    set_fault(motion_->faulted() ? kFaultArm : kFaultLinkError, "fr3: " + s.error);
    return false;
  }
  {
    std::lock_guard<std::mutex> g(mu_);
    status_ = DriverStatus{true, kFaultNone, ""};
    state_ = motion_->state();
    state_t_ns_ = mono_ns();
    fresh_ = true;
    have_target_ = false;
  }
  run_ = true;
  thread_ = std::thread([this] { loop(); });
  return true;
}

void Fr3Driver::loop() {
  int64_t last_state = mono_ns();
  while (run_) {
    {
      std::lock_guard<std::mutex> g(mu_);
      if (estopped_)
        motion_->set_target(motion_->interp().pose());  // brake to rest within the limits, hold
      else if (have_target_ && motion_->set_target(target_))
        applied_seq_ = target_seq_;
    }
    int r = motion_->cycle(5000);
    int64_t now = mono_ns();
    if (r < 0) {
      const std::string &f = motion_->fault();
      int32_t code = motion_->fault_errors().any() || f.rfind("motion ended", 0) == 0 ? kFaultArm
                     : f.find("robot state") != std::string::npos                      ? kFaultProtocol
                                                                                        : kFaultLinkError;
      set_fault(code, "fr3: " + f);
      std::lock_guard<std::mutex> g(mu_);
      stats_ = motion_->stats();
      return;
    }
    if (r == 0 && now - last_state > int64_t(p_.link_timeout_ms) * 1000000) {
      set_fault(kFaultLinkTimeout, "fr3: no robot state for " + std::to_string(p_.link_timeout_ms) + " ms");
    }
    if (r == 1) {
      last_state = now;
      std::lock_guard<std::mutex> g(mu_);
      state_ = motion_->state();
      state_t_ns_ = now;
      fresh_ = true;
      if (status_.fault_code == kFaultLinkTimeout) status_ = DriverStatus{true, kFaultNone, ""};
      if ((motion_->stats().cycles & 63) == 0) stats_ = motion_->stats();
    }
  }
  std::lock_guard<std::mutex> g(mu_);
  stats_ = motion_->stats();
}

bool Fr3Driver::cycle(int64_t now_ns, const ArmTarget *arm, const GripperTarget *gripper, ArmReading &out) {
  (void)gripper;  // the Franka Hand (TCP 1338) is not driven by this driver yet
  bool down;
  {
    std::lock_guard<std::mutex> g(mu_);
    down = !run_ && !status_.connected;
  }
  if (down) {
    // Reconnect at most once a second (connect() waits up to timeout_ms).
    if (now_ns - last_connect_ns_ >= 1000000000LL) {
      last_connect_ns_ = now_ns;
      connect();
    }
    return false;
  }
  std::lock_guard<std::mutex> g(mu_);
  if (arm && !estopped_ && status_.fault_code == kFaultNone) {
    target_ = iso_from_pose(arm->flange_pose);
    target_seq_ = arm->seq;
    have_target_ = true;
  }
  if (status_.fault_code != kFaultNone) return false;
  if (fresh_) {
    out.t_ns = state_t_ns_;
    out.flange_pose = pose_from_iso(fr3::pose_from_column_major(state_.O_T_EE));
    for (int i = 0; i < 6; ++i) out.flange_twist[i] = state_.O_dP_EE_c[static_cast<size_t>(i)];
    out.command_seq_applied = applied_seq_;
    out.has_gripper = false;
    fresh_ = false;
  }
  return true;
}

void Fr3Driver::estop() {
  std::lock_guard<std::mutex> g(mu_);
  estopped_ = true;
  have_target_ = false;
}

bool Fr3Driver::reset() {
  {
    std::lock_guard<std::mutex> g(mu_);
    estopped_ = false;
    have_target_ = false;
    if (status_.fault_code == kFaultNone) return true;
  }
  stop_loop();
  if (motion_ && client_.connected() && motion_->faulted()) {
    fr3::Status s = motion_->recover(p_.timeout_ms);
    if (!s.ok) {
      set_fault(kFaultArm, "fr3: " + s.error);
      return false;
    }
    s = motion_->begin(p_.timeout_ms);
    if (!s.ok) {
      set_fault(kFaultArm, "fr3: " + s.error);
      return false;
    }
    {
      std::lock_guard<std::mutex> g(mu_);
      status_ = DriverStatus{true, kFaultNone, ""};
      state_ = motion_->state();
      fresh_ = true;
    }
    run_ = true;
    thread_ = std::thread([this] { loop(); });
    return true;
  }
  return connect();
}

DriverStatus Fr3Driver::status() const {
  std::lock_guard<std::mutex> g(mu_);
  return status_;
}

fr3::MotionStats Fr3Driver::stats() const {
  std::lock_guard<std::mutex> g(mu_);
  return stats_;
}

}  // namespace d6::arm
