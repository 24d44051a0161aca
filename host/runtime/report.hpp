#pragma once
/// @file report.hpp
/// A process's run report (`--stats FILE`): written at exit as JSON, for
/// `make bench` and the demo: wall time, CPU time (user + system, getrusage)
/// and its share of one core, and whatever the process adds: histograms
/// (count, p50, p99, max in µs) and single values.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

#include "runtime/stats.hpp"

namespace d6::rt {

class RunReport {
 public:
  explicit RunReport(std::string node);
  void histogram(const std::string &name, const Histogram &h);
  void value(const std::string &name, double v);
  /// The JSON as it would be written now (CPU and wall time up to now).
  nlohmann::json json() const;
  /// Writes json() to path through a temporary file + rename; false (and errno) on failure.
  bool write(const std::string &path) const;

 private:
  std::string node_;
  int64_t start_ns_;
  nlohmann::json extra_;
};

}  // namespace d6::rt
