#include "netem/netem.hpp"

#include <cmath>

namespace d6 {
namespace netem {

std::string LinkParams::invalid_field() const {
  if (!(std::isfinite(delay_mean_s) && delay_mean_s >= 0.0 && delay_mean_s < 1e4))
    return "delay_mean_s";
  if (!(std::isfinite(delay_std_s) && delay_std_s >= 0.0 && delay_std_s < 1e4))
    return "delay_std_s";
  if (!(std::isfinite(loss_probability) && loss_probability >= 0.0 && loss_probability <= 1.0))
    return "loss_probability";
  return {};
}

LinkParams Profile::link(std::uint64_t seed, bool allow_reordering) const {
  LinkParams p;
  p.delay_mean_s = delay_mean_s;
  p.delay_std_s = delay_std_s;
  p.loss_probability = loss_probability;
  p.allow_reordering = allow_reordering;
  p.seed = seed;
  return p;
}

const Profile kLocal{"local", 0.000, 0.000, 0.000};
const Profile kGood{"good", 0.040, 0.010, 0.000};
const Profile kFair{"fair", 0.080, 0.020, 0.005};
const Profile kPoor{"poor", 0.120, 0.040, 0.010};

const std::vector<Profile> &profiles() {
  static const std::vector<Profile> all{kLocal, kGood, kFair, kPoor};
  return all;
}

std::optional<Profile> profile_by_name(const std::string &name) {
  for (const Profile &p : profiles())
    if (name == p.name) return p;
  return std::nullopt;
}

namespace {
std::uint64_t splitmix64(std::uint64_t &x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
inline std::uint64_t rotl(std::uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}
constexpr double kTwoPi = 6.28318530717958647692;
}  // namespace

Rng::Rng(std::uint64_t seed) {
  std::uint64_t x = seed;
  for (auto &s : s_) s = splitmix64(x);
}

std::uint64_t Rng::next_u64() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform() {
  return static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
}

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(kTwoPi * u2);
  has_spare_ = true;
  return r * std::cos(kTwoPi * u2);
}

Link::Link(const LinkParams &p) : params_(p), invalid_(p.invalid_field()), rng_(p.seed) {}

Fate Link::transmit(std::int64_t send_ns) {
  ++sent_;
  Fate f;
  if (!ok()) {
    ++lost_;
    f.lost = true;
    return f;
  }
  // Always draw both numbers, so the delay sequence does not depend on the
  // loss probability (comparable runs across conditions with one seed).
  const double u = rng_.uniform();
  const double n = rng_.normal();
  if (u < params_.loss_probability) {
    ++lost_;
    f.lost = true;
    return f;
  }
  double d = params_.delay_mean_s + params_.delay_std_s * n;
  if (d < 0.0) d = 0.0;
  std::int64_t arrival = send_ns + static_cast<std::int64_t>(std::llround(d * 1e9));
  if (!params_.allow_reordering && arrival < last_arrival_ns_) arrival = last_arrival_ns_;
  if (arrival > last_arrival_ns_) last_arrival_ns_ = arrival;
  f.arrival_ns = arrival;
  f.delay_ns = arrival - send_ns;
  return f;
}

}  // namespace netem
}  // namespace d6
