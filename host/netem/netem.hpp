#pragma once
/// @file netem.hpp
/// Network emulation model (paper Sec. V-A, Table I): the server delays, jitters
/// and drops teleop messages in the application, as the paper's server does
/// (there is no tc netem on these machines). One Link per direction.
///
/// Model, per packet sent at time t_s:
///   - lost with probability `loss_probability` (independent Bernoulli);
///   - otherwise delayed by d = max(0, N(delay_mean_s, delay_std_s²));
///   - arrival t_a = t_s + d; with allow_reordering = false the link is FIFO:
///     t_a = max(t_s + d, previous arrival), so packets never overtake.
/// The random numbers come from xoshiro256** seeded by splitmix64(seed) and a
/// Box–Muller normal written here, so a seed gives the same sequence with
/// every compiler and standard library. Pure: time passed in (ns), no clock
/// reads, no I/O. Library target `d6_netem`, include "netem/netem.hpp".

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace d6 {
namespace netem {

/// Parameters of one direction.
struct LinkParams {
  double delay_mean_s = 0.0;      ///< mean one-way delay, s, ≥ 0
  double delay_std_s = 0.0;       ///< standard deviation (jitter), s, ≥ 0
  double loss_probability = 0.0;  ///< per-packet loss, [0, 1]
  /// true: each packet keeps its own delay and may overtake (like Linux netem
  /// with jitter); false: FIFO, a packet never arrives before its predecessor.
  bool allow_reordering = true;
  std::uint64_t seed = 1;  ///< RNG seed

  /// Empty string if valid, else the offending field name
  /// ("delay_mean_s", "delay_std_s", "loss_probability").
  std::string invalid_field() const;
};

/// A named condition of Table I.
struct Profile {
  const char *name;  ///< "local", "good", "fair", "poor"
  double delay_mean_s;
  double delay_std_s;
  double loss_probability;
  /// LinkParams for one direction with this profile and seed.
  LinkParams link(std::uint64_t seed, bool allow_reordering = true) const;
};

/// Table I: local 0/0/0 %, good 40±10 ms 0 %, fair 80±20 ms 0.5 %, poor 120±40 ms 1 %.
extern const Profile kLocal, kGood, kFair, kPoor;
/// The four profiles in Table I order.
const std::vector<Profile> &profiles();
/// Profile by name (case-sensitive, as above); nullopt if unknown.
std::optional<Profile> profile_by_name(const std::string &name);

/// xoshiro256** with splitmix64 seeding, and a portable N(0,1).
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1);
  std::uint64_t next_u64();
  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  /// Standard normal (Box–Muller, pairs cached).
  double normal();

 private:
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// Fate of one packet.
struct Fate {
  bool lost = false;
  std::int64_t arrival_ns = 0;  ///< valid if !lost
  std::int64_t delay_ns = 0;    ///< arrival − send (valid if !lost)
};

/// One direction of the emulated network.
class Link {
 public:
  /// Invalid parameters are rejected: see ok() / invalid_field().
  explicit Link(const LinkParams &p = {});
  bool ok() const { return invalid_.empty(); }
  const std::string &invalid_field() const { return invalid_; }
  const LinkParams &params() const { return params_; }

  /// Decides the fate of a packet sent at send_ns (send times non-decreasing).
  /// An invalid link loses everything.
  Fate transmit(std::int64_t send_ns);

  std::uint64_t sent() const { return sent_; }
  std::uint64_t lost() const { return lost_; }

 private:
  LinkParams params_;
  std::string invalid_;
  Rng rng_;
  std::int64_t last_arrival_ns_ = INT64_MIN;
  std::uint64_t sent_ = 0, lost_ = 0;
};

/// A Link with a queue of payloads: send() now, receive() what has arrived.
/// Delivery order is arrival time, ties by send order.
template <class T>
class DelayLine {
 public:
  explicit DelayLine(const LinkParams &p = {}) : link_(p) {}
  Link &link() { return link_; }
  const Link &link() const { return link_; }

  /// Sends a payload at send_ns. Returns false if the packet was lost.
  bool send(const T &payload, std::int64_t send_ns) {
    Fate f = link_.transmit(send_ns);
    if (f.lost) return false;
    Item it{f.arrival_ns, order_++, payload};
    auto pos = queue_.end();
    while (pos != queue_.begin()) {
      auto prev = pos - 1;
      if (prev->arrival_ns < it.arrival_ns ||
          (prev->arrival_ns == it.arrival_ns && prev->order < it.order))
        break;
      pos = prev;
    }
    queue_.insert(pos, std::move(it));
    return true;
  }

  /// Pops the next payload that has arrived by now_ns; false if none.
  bool receive(std::int64_t now_ns, T &out, std::int64_t *arrival_ns = nullptr) {
    if (queue_.empty() || queue_.front().arrival_ns > now_ns) return false;
    out = std::move(queue_.front().payload);
    if (arrival_ns) *arrival_ns = queue_.front().arrival_ns;
    queue_.pop_front();
    return true;
  }

  /// Arrival time of the next payload, or nullopt when nothing is in flight.
  std::optional<std::int64_t> next_arrival_ns() const {
    if (queue_.empty()) return std::nullopt;
    return queue_.front().arrival_ns;
  }
  std::size_t in_flight() const { return queue_.size(); }

 private:
  struct Item {
    std::int64_t arrival_ns;
    std::uint64_t order;
    T payload;
  };
  Link link_;
  std::deque<Item> queue_;
  std::uint64_t order_ = 0;
};

}  // namespace netem
}  // namespace d6
