#include "arm/guard.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "se3/se3.h"

namespace d6::arm {

namespace {
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

Eigen::Matrix3d rot(const Vec6 &p) {
  const double rpy[3] = {p[3], p[4], p[5]};
  double R[3][3];
  se3_rot_from_rpy(rpy, R);
  return Eigen::Map<const RowMat3>(&R[0][0]);
}

bool finite6(const Vec6 &v) { return v.allFinite(); }

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}
}  // namespace

const char *fault_name(int32_t code) {
  switch (code) {
    case kFaultNone: return "none";
    case kFaultNotConnected: return "not connected";
    case kFaultLinkTimeout: return "link timeout";
    case kFaultLinkError: return "link error";
    case kFaultProtocol: return "protocol error";
    case kFaultArm: return "arm error";
    default: return "unknown fault";
  }
}

const char *to_string(Offer o) {
  switch (o) {
    case Offer::Accepted: return "accepted";
    case Offer::EStop: return "estop";
    case Offer::Reset: return "reset";
    case Offer::Invalid: return "invalid";
    case Offer::Late: return "late";
  }
  return "?";
}

double rotation_angle(const Vec6 &a, const Vec6 &b) {
  const Eigen::Matrix3d rel = rot(a).transpose() * rot(b);
  const double c = std::clamp((rel.trace() - 1.0) * 0.5, -1.0, 1.0);
  return std::acos(c);
}

Eigen::Vector3d rotate_towards(const Vec6 &a, const Vec6 &b, double max_rad) {
  const Eigen::Matrix3d Ra = rot(a);
  const Eigen::AngleAxisd rel(Ra.transpose() * rot(b));
  const double ang = std::min(rel.angle(), std::max(max_rad, 0.0));
  const RowMat3 R = Ra * Eigen::AngleAxisd(ang, rel.axis()).toRotationMatrix();
  double Rc[3][3];
  Eigen::Map<RowMat3> Rm(&Rc[0][0]);
  Rm = R;
  double rpy[3];
  se3_rpy_from_rot(Rc, rpy);
  return {rpy[0], rpy[1], rpy[2]};
}

std::string GuardParams::check() const {
  if (!box_min.allFinite() || !box_max.allFinite()) return "workspace box must be finite";
  for (int i = 0; i < 3; ++i)
    if (!(box_min[i] < box_max[i])) return "workspace box: min must be < max on every axis";
  const struct {
    const char *name;
    double v;
  } pos[] = {{"max_step_m", max_step_m},       {"max_step_rad", max_step_rad}, {"max_speed_mps", max_speed_mps},
             {"max_speed_radps", max_speed_radps}, {"max_jump_m", max_jump_m},   {"max_jump_rad", max_jump_rad},
             {"command_timeout_s", command_timeout_s}};
  for (const auto &f : pos)
    if (!(std::isfinite(f.v) && f.v > 0)) return std::string(f.name) + " must be a finite number > 0";
  return "";
}

Guard::Guard(const GuardParams &p) : p_(p), timeout_ns_(static_cast<int64_t>(p.command_timeout_s * 1e9)) {}

bool Guard::stream_fresh(int64_t now_ns) const {
  return last_accept_ns_ != 0 && now_ns - last_accept_ns_ <= timeout_ns_;
}

Offer Guard::offer(const Command &c, int64_t arrival_ns) {
  if (c.request == 1) {  // e-stop: honoured from any well-formed message
    if (!estop_) ++n_.estops;
    estop_ = true;
    base_valid_ = false;
    return Offer::EStop;
  }
  if (c.request != 0 && c.request != 2) {
    ++n_.invalid;
    return Offer::Invalid;
  }
  if (c.seq <= 0 || c.t_ns - arrival_ns > timeout_ns_) {  // no seq, or stamped in the future
    ++n_.invalid;
    return Offer::Invalid;
  }
  if (arrival_ns - c.t_ns > timeout_ns_) {
    ++n_.late;
    return Offer::Late;
  }
  if (c.request == 2) {
    estop_ = false;
    refused_ = false;
    base_valid_ = false;
    new_cmd_ = false;
    last_accept_ns_ = 0;  // a reset starts a new stream: hold until the next command
    return Offer::Reset;
  }
  if (!finite6(c.target)) {
    ++n_.invalid;
    invalid_flag_ = kGuardRefused;
    return Offer::Invalid;
  }
  const bool fresh = stream_fresh(arrival_ns);
  if (fresh && c.seq <= last_seq_) {
    ++n_.late;
    return Offer::Late;
  }
  if (fresh && c.seq > last_seq_ + 1) n_.lost += static_cast<uint64_t>(c.seq - last_seq_ - 1);
  cmd_ = c;
  last_seq_ = c.seq;
  last_accept_ns_ = arrival_ns;
  have_cmd_ = true;
  new_cmd_ = true;
  ++n_.accepted;
  return Offer::Accepted;
}

GuardOutput Guard::step(int64_t now_ns, double dt_s, bool arm_ok, const Vec6 &current) {
  GuardOutput out;
  out.flags = invalid_flag_;
  if (invalid_flag_) out.reason = "non-finite target dropped";
  invalid_flag_ = 0;
  if (estop_) {
    out.mode = kModeEstop;
    out.reason = "e-stop latched (send a reset request)";
    return out;
  }
  if (!arm_ok || !finite6(current)) {
    out.mode = kModeFault;
    base_valid_ = false;
    return out;
  }
  if (!base_valid_) {
    setpoint_ = current;
    base_valid_ = true;
  }
  if (!have_cmd_ || last_accept_ns_ == 0) {
    base_valid_ = false;  // idle: commanding will start from wherever the arm is then
    out.mode = kModeIdle;
    return out;
  }
  out.send = true;
  out.target.seq = cmd_.seq;
  if (!stream_fresh(now_ns)) {
    if (!holding_) ++n_.watchdog_holds;
    holding_ = true;
    new_cmd_ = false;
    out.mode = kModeHold;
    out.flags |= kGuardWatchdog;
    out.target.flange_pose = setpoint_;
    out.reason = "no fresh command for " + fmt(static_cast<double>(now_ns - last_accept_ns_) * 1e-9) + " s: holding";
    return out;
  }
  holding_ = false;
  if (new_cmd_) {
    new_cmd_ = false;
    refused_ = false;
    target_flags_ = kGuardNone;
    target_ = cmd_.target;
    Eigen::Vector3d p = target_.head<3>();
    const Eigen::Vector3d pc = p.cwiseMax(p_.box_min).cwiseMin(p_.box_max);
    if (pc != p) {
      if (p_.workspace_action == Action::Refuse) {
        refused_ = true;
        refuse_reason_ = "target outside the workspace box";
      } else {
        target_.head<3>() = pc;
        target_flags_ = kGuardClampedWorkspace;
        ++n_.clamped_workspace;
      }
    }
    if (!refused_) {
      const double jump_m = (target_.head<3>() - setpoint_.head<3>()).norm();
      const double jump_rad = rotation_angle(setpoint_, target_);
      if (jump_m > p_.max_jump_m || jump_rad > p_.max_jump_rad) {
        refused_ = true;
        refuse_reason_ = "target " + fmt(jump_m) + " m / " + fmt(jump_rad) + " rad from the setpoint (max jump " +
                         fmt(p_.max_jump_m) + " m / " + fmt(p_.max_jump_rad) + " rad)";
      }
    }
    if (refused_) ++n_.refused;
  }
  out.flags |= target_flags_;
  if (refused_) {
    out.mode = kModeHold;
    out.flags |= kGuardRefused;
    out.target.flange_pose = setpoint_;
    out.reason = refuse_reason_;
    return out;
  }
  const double dt = std::isfinite(dt_s) && dt_s > 0 ? dt_s : 0.0;
  const double lim_m = std::min(p_.max_step_m, p_.max_speed_mps * dt);
  const double lim_rad = std::min(p_.max_step_rad, p_.max_speed_radps * dt);
  const Eigen::Vector3d d = target_.head<3>() - setpoint_.head<3>();
  const double dn = d.norm();
  const double ang = rotation_angle(setpoint_, target_);
  const bool over = dn > lim_m || ang > lim_rad;
  if (over && p_.step_action == Action::Refuse) {
    refused_ = true;
    refuse_reason_ = "target needs a step of " + fmt(dn) + " m / " + fmt(ang) + " rad (limit " + fmt(lim_m) +
                     " m / " + fmt(lim_rad) + " rad)";
    ++n_.refused;
    out.mode = kModeHold;
    out.flags |= kGuardRefused;
    out.target.flange_pose = setpoint_;
    out.reason = refuse_reason_;
    return out;
  }
  if (dn > lim_m)
    setpoint_.head<3>() += d * (lim_m / dn);
  else
    setpoint_.head<3>() = target_.head<3>();
  if (ang > lim_rad)
    setpoint_.tail<3>() = rotate_towards(setpoint_, target_, lim_rad);
  else
    setpoint_.tail<3>() = target_.tail<3>();
  if (over) {
    out.flags |= kGuardClampedStep;
    ++n_.clamped_step;
  }
  out.mode = kModePosition;
  out.target.flange_pose = setpoint_;
  return out;
}

std::string GripperGuardParams::check() const {
  if (!(std::isfinite(max_opening_m) && max_opening_m > 0)) return "max_opening_m must be a finite number > 0";
  if (!(std::isfinite(max_force_n) && max_force_n > 0)) return "max_force_n must be a finite number > 0";
  if (!(std::isfinite(command_timeout_s) && command_timeout_s > 0))
    return "command_timeout_s must be a finite number > 0";
  return "";
}

Offer GripperGuard::offer(const GripperTarget &g, int64_t t_ns, int64_t arrival_ns) {
  const int64_t timeout_ns = static_cast<int64_t>(p_.command_timeout_s * 1e9);
  const bool ok = (g.mode == 1 || g.mode == 2) && g.seq > 0 && std::isfinite(g.position_m) &&
                  std::isfinite(g.force_n) && std::isfinite(g.force_limit_n) && g.position_m >= 0 &&
                  g.position_m <= p_.max_opening_m && std::fabs(g.force_n) <= p_.max_force_n &&
                  g.force_limit_n >= 0 && g.force_limit_n <= p_.max_force_n && t_ns - arrival_ns <= timeout_ns;
  if (!ok) {
    ++invalid_;
    return Offer::Invalid;
  }
  const bool fresh = last_accept_ns_ != 0 && arrival_ns - last_accept_ns_ <= timeout_ns;
  if (arrival_ns - t_ns > timeout_ns || (fresh && g.seq <= last_seq_)) {
    ++late_;
    return Offer::Late;
  }
  g_ = g;
  have_ = true;
  last_seq_ = g.seq;
  last_accept_ns_ = arrival_ns;
  ++accepted_;
  return Offer::Accepted;
}

bool GripperGuard::target(int64_t now_ns, GripperTarget &out) const {
  if (!have_) return false;
  out = g_;
  const int64_t timeout_ns = static_cast<int64_t>(p_.command_timeout_s * 1e9);
  if (now_ns - last_accept_ns_ > timeout_ns && out.mode == 2) out.force_n = 0.0;  // stale: render nothing
  return true;
}

}  // namespace d6::arm
