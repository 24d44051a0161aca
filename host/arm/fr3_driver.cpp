#include "arm/fr3_driver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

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

Fr3Driver::~Fr3Driver() {
  // armd's clean stop: bring the motion to rest and end it (motion
  // generation finished), so the robot does not see a vanished client
  // (communication_constraints_violation). Bounded; not after a fault.
  const bool running = run_;
  stop_loop();
  if (running && motion_ && motion_->active() && !motion_->faulted()) motion_->finish(1000);
}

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

void Fr3Driver::hand_fault(int32_t code, const std::string &text) {
  hand_fault_ = code;
  hand_fault_text_ = text;
}

void Fr3Driver::hand_connect(int timeout_ms) {
  if (p_.hand_port <= 0) return;
  hand_inflight_ = 0;
  hand_sent_kind_ = -1;
  hand_have_state_ = false;
  fr3::Status s = hand_.connect(p_.host, static_cast<uint16_t>(p_.hand_port), timeout_ms);
  if (!s.ok) {
    hand_fault(kHandFaultLink, "fr3 hand: " + s.error);
    return;
  }
  hand_fault(kHandFaultNone, "");
  if (p_.hand_homing) {
    s = hand_.send_homing(hand_inflight_);
    hand_inflight_cmd_ = static_cast<uint16_t>(fr3::HandCommand::kHoming);
    if (!s.ok) hand_fault(kHandFaultLink, "fr3 hand: " + s.error);
    ++hand_sent_;
  }
}

void Fr3Driver::hand_cycle(int64_t now_ns, const GripperTarget *g) {
  if (p_.hand_port <= 0) return;
  if (!hand_.connected()) {
    if (now_ns - hand_last_try_ns_ >= 1000000000LL) {
      hand_last_try_ns_ = now_ns;
      hand_connect(std::min(p_.timeout_ms, 50));  // armd's thread: keep the cycle short
    }
    if (!hand_.connected()) return;
  }
  std::vector<fr3::HandResponse> rs;
  fr3::Status s = hand_.poll(0, rs);
  if (!s.ok) {  // the client has closed the connection: retried in a second
    hand_last_try_ns_ = now_ns;
    hand_fault(s.error.find("closed") != std::string::npos ? kHandFaultLink : kHandFaultProtocol, "fr3 hand: " + s.error);
    return;
  }
  for (const auto &r : rs) {
    if (r.command_id != hand_inflight_) continue;  // an answer to a command we no longer wait for (Stop)
    hand_inflight_ = 0;
    if (r.status == fr3::kHandSuccess || (r.status == fr3::kHandUnsuccessful && r.command == 2)) {
      // A grasp that closed on nothing ran correctly: nothing held, no fault.
      if (hand_fault_ == kHandFaultCommand) hand_fault(kHandFaultNone, "");
    } else {
      hand_fault(kHandFaultCommand, std::string("fr3 hand: ") + fr3::hand_command_name(r.command) + " " +
                                        fr3::hand_status_name(r.status));
      // Not retried: the next target that differs from this one is sent.
    }
  }
  fr3::Status err;
  fr3::HandState st;
  int got = hand_.receive_state(st, err);
  if (got < 0) {
    hand_.close();
    hand_last_try_ns_ = now_ns;
    hand_fault(kHandFaultProtocol, "fr3 hand: " + err.error);
    return;
  }
  if (got == 1) {
    hand_state_ = st;
    hand_have_state_ = true;
  }
  if (!g || hand_estop_ || hand_inflight_ || !hand_have_state_) return;
  const double wmax = hand_state_.max_width_m;
  int kind = 0;  // 0 move, 1 grasp
  double width = 0, force = 0;
  if (g->mode == 2) {
    force = std::min(std::max(g->force_n, 0.0), fr3::kHandMaxForceN);
    kind = force > 0 ? 1 : 0;
    width = kind ? 0.0 : wmax;
  } else {
    width = std::min(std::max(g->position_m, 0.0), wmax);
    if (g->force_limit_n > 0 && width < hand_state_.width_m - p_.hand_deadband_m) {
      kind = 1;
      force = std::min(g->force_limit_n, fr3::kHandMaxForceN);
    }
  }
  if (kind == hand_sent_kind_ && std::fabs(width - hand_sent_width_) < p_.hand_deadband_m &&
      std::fabs(force - hand_sent_force_) < 1.0)
    return;
  if (kind == 1) {
    fr3::HandGrasp gr;
    gr.width_m = width;
    gr.epsilon_inner_m = width;             // anywhere between closed ...
    gr.epsilon_outer_m = wmax - width;      // ... and open counts as a grasp
    gr.speed_mps = p_.hand_speed_mps;
    gr.force_n = force;
    s = hand_.send_grasp(gr, hand_inflight_);
    hand_inflight_cmd_ = static_cast<uint16_t>(fr3::HandCommand::kGrasp);
  } else {
    s = hand_.send_move(width, p_.hand_speed_mps, hand_inflight_);
    hand_inflight_cmd_ = static_cast<uint16_t>(fr3::HandCommand::kMove);
  }
  if (!s.ok) {
    hand_inflight_ = 0;
    hand_last_try_ns_ = now_ns;
    hand_fault(kHandFaultLink, "fr3 hand: " + s.error);
    return;
  }
  ++hand_sent_;
  hand_sent_kind_ = kind;
  hand_sent_width_ = width;
  hand_sent_force_ = force;
  hand_force_now_ = force;
}

bool Fr3Driver::connect() {
  stop_loop();
  if (p_.hand_port > 0 && !hand_.connected()) hand_connect(p_.timeout_ms);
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
  motion_->record_compute = p_.record_compute;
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
  hand_cycle(now_ns, gripper);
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
    fresh_ = false;
  }
  out.has_gripper = p_.hand_port > 0;
  out.gripper_position_m = hand_have_state_ ? hand_state_.width_m : 0.0;
  out.gripper_force_n = hand_have_state_ && hand_state_.is_grasped ? hand_force_now_ : 0.0;
  out.gripper_fault = hand_fault_;
  return true;
}

void Fr3Driver::estop() {
  if (hand_.connected() && !hand_estop_) {
    uint32_t id = 0;
    if (hand_.send_stop(id).ok) ++hand_sent_;
    hand_inflight_ = 0;  // the Stop preempts; the answer to the stopped command is not waited for
    hand_sent_kind_ = -1;
  }
  hand_estop_ = true;
  std::lock_guard<std::mutex> g(mu_);
  estopped_ = true;
  have_target_ = false;
}

bool Fr3Driver::reset() {
  hand_estop_ = false;
  if (hand_fault_ == kHandFaultCommand) hand_fault(kHandFaultNone, "");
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
