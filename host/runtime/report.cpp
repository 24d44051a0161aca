#include "runtime/report.hpp"

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>

#include "runtime/clock.hpp"

namespace d6::rt {

RunReport::RunReport(std::string node) : node_(std::move(node)), start_ns_(now_ns()), extra_(nlohmann::json::object()) {}

void RunReport::histogram(const std::string &name, const Histogram &h) {
  extra_[name] = {{"count", h.count()},
                  {"p50_us", 1e-3 * static_cast<double>(h.percentile_ns(0.50))},
                  {"p99_us", 1e-3 * static_cast<double>(h.percentile_ns(0.99))},
                  {"max_us", 1e-3 * static_cast<double>(h.max_ns())},
                  {"mean_us", 1e-3 * h.mean_ns()}};
}

void RunReport::value(const std::string &name, double v) { extra_[name] = v; }

nlohmann::json RunReport::json() const {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const double cpu = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                     1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  const double wall = 1e-9 * static_cast<double>(now_ns() - start_ns_);
  nlohmann::json j = extra_;
  j["node"] = node_;
  j["pid"] = static_cast<int>(getpid());
  j["wall_s"] = wall;
  j["cpu_s"] = cpu;
  j["cpu_pct_of_core"] = wall > 0 ? 100.0 * cpu / wall : 0.0;
  return j;
}

bool RunReport::write(const std::string &path) const {
  const auto slash = path.rfind('/');
  if (slash != std::string::npos && slash > 0) ::mkdir(path.substr(0, slash).c_str(), 0755);  // one level, as --out/stats
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  FILE *f = std::fopen(tmp.c_str(), "w");
  if (!f) return false;
  const std::string s = json().dump(2) + "\n";
  const bool ok = std::fwrite(s.data(), 1, s.size(), f) == s.size();
  if (std::fclose(f) != 0 || !ok) {
    std::remove(tmp.c_str());
    return false;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

}  // namespace d6::rt
