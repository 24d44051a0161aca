#pragma once
/// @file stats.hpp
/// Constant-memory latency/jitter statistics for the loops: a histogram with
/// 1 µs bins up to 100 ms (one overflow bin), percentiles by bin, exact max.
#include <algorithm>
#include <cstdint>
#include <vector>

namespace d6::rt {

class Histogram {
 public:
  static constexpr int64_t kBinNs = 1000;
  static constexpr size_t kBins = 100000;  ///< 100 ms
  Histogram() : bins_(kBins + 1, 0) {}
  void add(int64_t ns) {
    if (ns < 0) ns = 0;
    const size_t b = std::min<size_t>(static_cast<size_t>(ns / kBinNs), kBins);
    ++bins_[b];
    ++n_;
    max_ = std::max(max_, ns);
    sum_ += static_cast<double>(ns);
  }
  uint64_t count() const { return n_; }
  int64_t max_ns() const { return max_; }
  double mean_ns() const { return n_ ? sum_ / static_cast<double>(n_) : 0.0; }
  /// The upper edge of the bin holding the p-quantile (p in [0, 1]); 0 when empty.
  int64_t percentile_ns(double p) const {
    if (n_ == 0) return 0;
    const uint64_t target = std::max<uint64_t>(1, static_cast<uint64_t>(p * static_cast<double>(n_) + 0.5));
    uint64_t acc = 0;
    for (size_t i = 0; i <= kBins; ++i) {
      acc += bins_[i];
      if (acc >= target) return i == kBins ? max_ : std::min<int64_t>(static_cast<int64_t>(i + 1) * kBinNs, max_);
    }
    return max_;
  }
  void clear() {
    std::fill(bins_.begin(), bins_.end(), 0);
    n_ = 0;
    max_ = 0;
    sum_ = 0;
  }

 private:
  std::vector<uint64_t> bins_;
  uint64_t n_ = 0;
  int64_t max_ = 0;
  double sum_ = 0;
};

}  // namespace d6::rt
