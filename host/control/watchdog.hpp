#pragma once
/// @file watchdog.hpp
/// Latest-sample hold with a watchdog, for the f_tele streams (paper Sec.
/// III-C): between updates the receiver holds the newest sample; when no new
/// sample has *arrived* for longer than the timeout the stream is stale and the
/// controller takes its safe fallback (follower: hold the pose target, leader:
/// zero haptic reference; see FollowerInput::target_fresh,
/// LeaderInput::reference_fresh).
///
/// Staleness is measured from the local arrival time (the receiver's monotonic
/// clock), so it needs no clock synchronisation with the sender; the sender's
/// stamp is kept for latency statistics. Samples are ordered by sequence
/// number: an older or duplicate sequence number (reordering, replays) is
/// rejected and counted, so the held sample never goes back in time.
/// Pure: time passed in (ns), no clock reads, header-only.

#include <cstdint>
#include <type_traits>
#include <utility>

namespace d6 {
namespace control {

/// Watchdog parameters.
struct WatchdogParams {
  /// Stale after this long without an accepted sample, s (> 0). Default 0.25 s:
  /// 12.5 periods at f_tele = 50 Hz, above the "Poor" delay+jitter (120 ± 40 ms).
  double timeout_s = 0.25;
  bool valid() const { return timeout_s > 0.0 && timeout_s < 1e6; }
};

/// What poll() reports.
struct WatchdogStatus {
  bool fresh = false;      ///< a sample arrived within the timeout
  bool timed_out = false;  ///< this poll made the stream stale (edge)
  bool recovered = false;  ///< fresh again after a timeout (edge)
  double age_s = 0.0;      ///< time since the last accepted arrival (∞ → 1e300 before any)
};

namespace detail {
template <class T, class = void>
struct has_set_zero : std::false_type {};
template <class T>
struct has_set_zero<T, std::void_t<decltype(std::declval<T &>().setZero())>> : std::true_type {};
/// T{} — and zeroed for Eigen types, whose default constructor leaves them uninitialised.
template <class T>
T zero_value() {
  T v{};
  if constexpr (has_set_zero<T>::value) v.setZero();
  return v;
}
}  // namespace detail

template <class T>
class LatestSampleHold {
 public:
  explicit LatestSampleHold(WatchdogParams p = {}) : params_(p), value_(detail::zero_value<T>()) {}
  void set_params(const WatchdogParams &p) { params_ = p; }
  const WatchdogParams &params() const { return params_; }

  /// Forgets everything (no sample, counters zero).
  void reset() { *this = LatestSampleHold(params_); }

  /// Offers a received sample with its sequence number, the sender's stamp and
  /// the local arrival time. Returns true if it became the held sample.
  bool offer(const T &value, std::uint64_t seq, std::int64_t sender_stamp_ns,
             std::int64_t arrival_ns) {
    if (has_ && seq <= seq_) {
      ++rejected_;
      return false;
    }
    value_ = value;
    seq_ = seq;
    stamp_ns_ = sender_stamp_ns;
    arrival_ns_ = arrival_ns;
    has_ = true;
    ++accepted_;
    return true;
  }

  /// A restarted sender counts from 1 again: forgets the sequence number only
  /// (the held value, the counters and the watchdog state stay), so the next
  /// offer is accepted whatever its seq.
  void restart_sequence() { seq_ = 0; }

  /// Watchdog evaluation at local time now_ns; updates the edge flags and counters.
  WatchdogStatus poll(std::int64_t now_ns) {
    WatchdogStatus s;
    s.age_s = has_ ? static_cast<double>(now_ns - arrival_ns_) * 1e-9 : 1e300;
    s.fresh = has_ && s.age_s <= params_.timeout_s;
    s.timed_out = was_fresh_ && !s.fresh;
    s.recovered = !was_fresh_ && s.fresh && timeouts_ > 0;
    if (s.timed_out) ++timeouts_;
    was_fresh_ = s.fresh;
    return s;
  }

  bool has_sample() const { return has_; }
  /// The held sample (T{}, or zero for Eigen types, before the first one).
  const T &value() const { return value_; }
  std::uint64_t seq() const { return seq_; }
  std::int64_t sender_stamp_ns() const { return stamp_ns_; }
  std::int64_t arrival_ns() const { return arrival_ns_; }
  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t rejected() const { return rejected_; }  ///< old/duplicate sequence numbers
  std::uint64_t timeouts() const { return timeouts_; }  ///< fresh → stale transitions

 private:
  WatchdogParams params_;
  T value_;
  std::uint64_t seq_ = 0;
  std::int64_t stamp_ns_ = 0;
  std::int64_t arrival_ns_ = 0;
  bool has_ = false;
  bool was_fresh_ = false;
  std::uint64_t accepted_ = 0, rejected_ = 0, timeouts_ = 0;
};

}  // namespace control
}  // namespace d6
