// d6-log: reads an LCM log (lcm-logger) of a run.
//   d6-log channels LOG                  channels with type, message count, rate
//   d6-log csv LOG CHANNEL [--out FILE]  one channel decoded to CSV columns
//   d6-log metrics LOG --out FILE        the bilateral metrics (keys of d6sim experiment bilateral)
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bilateral_metrics.hpp"
#include "d6lcm_csv.hpp"
#include "log_reader.hpp"
#include "runtime/process.hpp"

namespace rt = d6::rt;
using namespace d6log;

namespace {

int cmd_channels(const std::string &path) {
  struct Stat {
    uint64_t n = 0, bytes = 0;
    int64_t first = 0, last = 0;
    std::string type;
  };
  std::map<std::string, Stat> st;
  LogReader log(path);
  Event e;
  while (log.next(e)) {
    Stat &s = st[e.channel];
    if (s.n == 0) {
      s.first = e.timestamp_us;
      s.type = type_name(fingerprint(e.data));
    }
    ++s.n;
    s.bytes += e.data.size();
    s.last = e.timestamp_us;
  }
  std::printf("%-24s %-20s %10s %10s %10s\n", "channel", "type", "messages", "rate_hz", "bytes");
  for (const auto &kv : st) {
    const Stat &s = kv.second;
    const double span = 1e-6 * static_cast<double>(s.last - s.first);
    const double rate = s.n > 1 && span > 0 ? static_cast<double>(s.n - 1) / span : 0.0;
    std::printf("%-24s %-20s %10llu %10.1f %10llu\n", kv.first.c_str(), s.type.empty() ? "?" : s.type.c_str(),
                static_cast<unsigned long long>(s.n), rate, static_cast<unsigned long long>(s.bytes));
  }
  if (log.truncated()) std::fprintf(stderr, "d6-log: %s is truncated: read up to the cut\n", path.c_str());
  return 0;
}

int cmd_csv(const std::string &path, const std::string &channel, const std::string &out_path) {
  LogReader log(path);
  std::ofstream file;
  if (!out_path.empty()) {
    file.open(out_path);
    if (!file) {
      std::fprintf(stderr, "d6-log: cannot write %s\n", out_path.c_str());
      return 1;
    }
  }
  std::ostream &out = out_path.empty() ? std::cout : file;
  Event e;
  int64_t fp = 0;
  uint64_t rows = 0, skipped = 0;
  std::string type;
  while (log.next(e)) {
    if (e.channel != channel) continue;
    if (fp == 0) {
      fp = fingerprint(e.data);
      type = type_name(fp);
      if (type.empty()) {
        std::fprintf(stderr, "d6-log: %s on %s is not a d6lcm type (fingerprint %016llx)\n", channel.c_str(),
                     path.c_str(), static_cast<unsigned long long>(fp));
        return 1;
      }
    }
    bool written = false;
    for_each_type([&](const auto *t) {
      using T = std::remove_cv_t<std::remove_pointer_t<decltype(t)>>;
      if (T::getHash() != fp) return;
      std::vector<std::string> cells;
      if (rows == 0) {
        cells.push_back("log_time_us");
        csv_header(t, "", cells);
        for (size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << cells[i];
        out << "\n";
        cells.clear();
      }
      T m{};
      if (!decode_as(e.data, m)) return;
      cells.push_back(std::to_string(e.timestamp_us));
      csv_row(m, cells);
      for (size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << cells[i];
      out << "\n";
      written = true;
    });
    if (written)
      ++rows;
    else
      ++skipped;
  }
  if (fp == 0) {
    std::fprintf(stderr, "d6-log: no messages on %s in %s\n", channel.c_str(), path.c_str());
    return 1;
  }
  std::fprintf(stderr, "d6-log: %s (%s): %llu rows, %llu messages not of that type or malformed%s\n", channel.c_str(),
               type.c_str(), static_cast<unsigned long long>(rows), static_cast<unsigned long long>(skipped),
               log.truncated() ? "; log truncated: read up to the cut" : "");
  return 0;
}

}  // namespace

int main(int argc, char **argv) {
  CLI::App app{"d6-log: reads an LCM log of a run (lcm-logger): channels, CSV export, bilateral metrics.", "d6-log"};
  app.require_subcommand(1);
  std::string path, channel, out, params_file = D6SIM_DEFAULT_PARAMS;
  std::vector<std::string> sets;
  BilateralLogOptions bo;
  auto *ch = app.add_subcommand("channels", "channels with their type, message count and rate");
  ch->add_option("log", path, "LCM log file")->required();
  auto *csv = app.add_subcommand("csv", "one channel's messages as CSV (d6lcm types; arrays as NAME[i])");
  csv->add_option("log", path, "LCM log file")->required();
  csv->add_option("channel", channel, "channel name, e.g. L.DELTA6_SAMPLE")->required();
  csv->add_option("--out", out, "CSV file (default: stdout)");
  auto *met = app.add_subcommand("metrics", "the bilateral metrics (keys of d6sim experiment bilateral) as JSON");
  met->add_option("log", path, "LCM log file")->required();
  met->add_option("--out", out, "metrics.json to write")->required();
  met->add_option("--params", params_file, "params.yaml of the run (bilateral.*, hand.*)")->check(CLI::ExistingFile);
  met->add_option("--set", sets, "override a parameter: key=value (repeatable), as the worlds had it");
  met->add_option("--leader-prefix", bo.leader_prefix, "channel prefix of the leader side (default L.)");
  met->add_option("--follower-prefix", bo.follower_prefix, "channel prefix of the follower side (default F.)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    return app.exit(e) == 0 ? rt::kExitOk : rt::kExitUsage;
  }
  try {
    if (ch->parsed()) return cmd_channels(path);
    if (csv->parsed()) return cmd_csv(path, channel, out);
    d6sim::Params p;
    try {
      p = d6sim::Params::load_file(params_file);
      for (const auto &s : sets) p.set(s);
    } catch (const d6sim::ConfigError &e) {
      std::fprintf(stderr, "d6-log: %s\n", e.what());
      return rt::kExitUsage;
    }
    d6sim::Metrics m = bilateral_metrics_from_log(path, p, bo);
    m.write(out);
    std::printf("d6-log metrics %s -> %s\n", path.c_str(), out.c_str());
    for (const char *k : {"E_sum_min_j", "E_sum_final_j", "contact_force_mean_n", "force_tracking_rmse_n",
                          "contact_samples", "osc_growth_ratio"})
      std::printf("  %-24s %g\n", k, m.get(k));
    if (m.get("log_truncated") > 0) std::fprintf(stderr, "d6-log: %s is truncated: read up to the cut\n", path.c_str());
  } catch (const d6sim::ConfigError &e) {
    std::fprintf(stderr, "d6-log: %s\n", e.what());
    return rt::kExitUsage;
  } catch (const std::exception &e) {
    std::fprintf(stderr, "d6-log: %s\n", e.what());
    return rt::kExitFailure;
  }
  return rt::kExitOk;
}
