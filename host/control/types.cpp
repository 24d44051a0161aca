#include "control/types.hpp"

#include <cmath>
#include <string>

namespace d6 {
namespace control {

FrameState FrameState::at(const Vec6 &pose) {
  FrameState s;
  s.pose = pose;
  return s;
}

void FrameState::stop() {
  twist.setZero();
  accel.setZero();
}

bool FrameState::finite() const {
  return all_finite(pose) && all_finite(twist) && all_finite(accel);
}

se3_state_t to_se3(const FrameState &s) {
  se3_state_t o;
  for (int i = 0; i < 6; ++i) {
    o.pose[i] = s.pose[i];
    o.twist[i] = s.twist[i];
    o.accel[i] = s.accel[i];
  }
  return o;
}

FrameState from_se3(const se3_state_t &s) {
  FrameState o;
  for (int i = 0; i < 6; ++i) {
    o.pose[i] = s.pose[i];
    o.twist[i] = s.twist[i];
    o.accel[i] = s.accel[i];
  }
  return o;
}

FrameState compose(const FrameState &a, const FrameState &b) {
  se3_state_t sa = to_se3(a), sb = to_se3(b), out;
  se3_compose(&sa, &sb, &out);
  return from_se3(out);
}

FrameState difference(const FrameState &a, const FrameState &b) {
  se3_state_t sa = to_se3(a), sb = to_se3(b), out;
  se3_difference(&sa, &sb, &out);
  return from_se3(out);
}

const char *fault_name(Fault f) {
  switch (f) {
    case Fault::None:
      return "none";
    case Fault::NotActive:
      return "not-active";
    case Fault::NonFiniteInput:
      return "non-finite-input";
    case Fault::InputOutOfRange:
      return "input-out-of-range";
    case Fault::BadTimeStep:
      return "bad-time-step";
    case Fault::NumericalFailure:
      return "numerical-failure";
  }
  return "unknown";
}

const char *lifecycle_name(Lifecycle s) {
  switch (s) {
    case Lifecycle::Unconfigured:
      return "unconfigured";
    case Lifecycle::Inactive:
      return "inactive";
    case Lifecycle::Active:
      return "active";
  }
  return "unknown";
}

std::string ParamError::message() const {
  return ok() ? std::string("ok") : parameter + ": " + reason;
}

namespace detail {

ParamError check_configurable(Lifecycle s) {
  if (s == Lifecycle::Active) return ParamError::bad("lifecycle", "configure() while active; deactivate() first");
  return ParamError::none();
}

static std::string idx(const std::string &name, int i) {
  return name + "[" + std::to_string(i) + "]";
}

ParamError check_positive(const std::string &name, const Vec6 &v) {
  for (int i = 0; i < 6; ++i)
    if (!(std::isfinite(v[i]) && v[i] > 0.0))
      return ParamError::bad(idx(name, i), "must be finite and > 0");
  return ParamError::none();
}

ParamError check_nonnegative(const std::string &name, const Vec6 &v) {
  for (int i = 0; i < 6; ++i)
    if (!(std::isfinite(v[i]) && v[i] >= 0.0))
      return ParamError::bad(idx(name, i), "must be finite and >= 0");
  return ParamError::none();
}

ParamError check_positive(const std::string &name, double v) {
  if (!(std::isfinite(v) && v > 0.0)) return ParamError::bad(name, "must be finite and > 0");
  return ParamError::none();
}

ParamError check_nonnegative(const std::string &name, double v) {
  if (!(std::isfinite(v) && v >= 0.0)) return ParamError::bad(name, "must be finite and >= 0");
  return ParamError::none();
}

ParamError check_range(const std::string &name, const Vec6 &v, double lo, double hi) {
  for (int i = 0; i < 6; ++i)
    if (!(std::isfinite(v[i]) && v[i] >= lo && v[i] <= hi))
      return ParamError::bad(idx(name, i),
                             "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return ParamError::none();
}

}  // namespace detail
}  // namespace control
}  // namespace d6
