// d6-log: reads an LCM log (lcm-logger) of a run.
//   d6-log channels LOG                  channels with type, message count, rate
//   d6-log csv LOG CHANNEL [--out FILE]  one channel decoded to CSV columns
//   d6-log metrics LOG --out FILE        the bilateral metrics (keys of d6sim experiment bilateral)
//   d6-log merge --out FILE LOG...       one log of several (e.g. two hosts' logs), by time
//   d6-log record [--lcm-url URL] FILE   records every channel of a bus, all its LCM lanes
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <thread>
#include <mutex>
#include <deque>
#include <condition_variable>
#include <chrono>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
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
#include "runtime/bus.hpp"
#include "runtime/clock.hpp"
#include "runtime/process.hpp"

namespace rt = d6::rt;
using namespace d6log;

namespace {

// The recorder: every channel of the bus at url, on every LCM lane (each
// high-rate channel has a udpm port of its own, host/runtime/bus.hpp, so one
// lcm-logger, which listens on one port, would miss them), into one LCM log
// in lcm-logger's format (liblcm's eventlog API; the timestamp is LCM's
// receive time, as lcm-logger writes it), replayable with lcm-logplayer.
// One process for all lanes: its file is flushed and synced (fdatasync) every
// flush_ms, as lcm-logger does; runs until SIGINT/SIGTERM, then takes what
// still arrives until the bus is quiet for 100 ms (at most 2 s) and closes
// the log. Exit 1 when the log cannot be written.
//
// The recorder's write side: the LCM handler (main thread) only queues a
// copy of each message; a writer thread, every flush_ms, writes them in time
// order and flushes + syncs the file, so a slow disk never holds up receiving (as
// lcm-logger's write thread). At most max_queued_bytes wait; beyond that a
// message is dropped and counted (the exit status says so).
class Recording {
 public:
  Recording(lcm_eventlog_t *log, int flush_ms, int64_t max_queued_bytes)
      : log_(log), flush_ms_(flush_ms), max_queued_(max_queued_bytes), writer_([this] { write_loop(); }) {}
  ~Recording() { finish(); }

  static void on_event(const lcm_recv_buf_t *rb, const char *channel, void *user) {
    static_cast<Recording *>(user)->push(rb, channel);
  }
  /// Writes what is queued, syncs and stops the writer. False on a write error.
  bool finish() {
    {
      std::lock_guard<std::mutex> g(m_);
      done_ = true;
    }
    cv_.notify_one();
    if (writer_.joinable()) writer_.join();
    return !failed_;
  }
  int64_t events() const { return events_; }
  int64_t bytes() const { return bytes_; }
  int64_t dropped() const { return dropped_; }

 private:
  void push(const lcm_recv_buf_t *rb, const char *channel) {
    Event e;
    e.timestamp_us = rb->recv_utime;
    e.channel = channel;
    const auto *d = static_cast<const uint8_t *>(rb->data);
    e.data.assign(d, d + rb->data_size);
    {
      std::lock_guard<std::mutex> g(m_);
      const int64_t sz = static_cast<int64_t>(e.data.size() + e.channel.size());
      if (queued_ + sz > max_queued_) {
        ++dropped_;
        return;
      }
      queued_ += sz;
      q_.push_back(std::move(e));
    }
  }
  // The lanes are received by threads of their own, so messages come out of
  // LCM nearly but not exactly in time order; the log is in time order (as
  // lcm-logplayer and d6-log expect): what waits is sorted by timestamp and
  // written once it is kHoldbackUs older than the newest message.
  static constexpr int64_t kHoldbackUs = 50000;
  void write_loop() {
    auto next_sync = std::chrono::steady_clock::now() + std::chrono::milliseconds(flush_ms_);
    std::deque<Event> batch;
    std::vector<Event> pending;
    int64_t newest = INT64_MIN, written_up_to = INT64_MIN;
    for (;;) {
      bool done = false;
      {
        std::unique_lock<std::mutex> g(m_);
        cv_.wait_until(g, next_sync, [&] { return done_; });  // every flush_ms (or at the end)
        batch.swap(q_);
        queued_ = 0;
        done = done_;
      }
      for (Event &e : batch) {
        newest = std::max(newest, e.timestamp_us);
        pending.push_back(std::move(e));
      }
      batch.clear();
      std::stable_sort(pending.begin(), pending.end(),
                       [](const Event &a, const Event &b) { return a.timestamp_us < b.timestamp_us; });
      size_t n_out = 0;
      while (n_out < pending.size() && (done || pending[n_out].timestamp_us <= newest - kHoldbackUs)) ++n_out;
      for (size_t i = 0; i < n_out; ++i) {
        Event &e = pending[i];
        if (failed_) break;
        // Later than the holdback (a thread stalled longer): kept, at the time already written.
        if (e.timestamp_us < written_up_to) e.timestamp_us = written_up_to;
        written_up_to = e.timestamp_us;
        if (!write_event(log_, events_, e)) {
          failed_ = true;
          break;
        }
        ++events_;
        bytes_ += static_cast<int64_t>(e.data.size());
      }
      pending.erase(pending.begin(), pending.begin() + static_cast<long>(n_out));
      const auto now = std::chrono::steady_clock::now();
      if (done || now >= next_sync) {
        if (!failed_ && (std::fflush(log_->f) != 0 || fdatasync(fileno(log_->f)) != 0)) failed_ = true;
        next_sync = now + std::chrono::milliseconds(flush_ms_);
      }
      if (done) {
        std::lock_guard<std::mutex> g(m_);
        if (q_.empty()) return;
      }
    }
  }

  lcm_eventlog_t *log_;
  const int flush_ms_;
  const int64_t max_queued_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<Event> q_;
  int64_t queued_ = 0;
  bool done_ = false;
  std::atomic<bool> failed_{false};
  std::atomic<int64_t> events_{0}, bytes_{0}, dropped_{0};
  std::thread writer_;  // last: starts after the members it uses
};

int cmd_record(const std::string &url, const std::string &out, int flush_ms) {
  const int stop_fd = rt::install_stop_handlers();
  const int n = rt::lanes_enabled(url) ? rt::kLanes : 1;
  std::vector<std::string> urls;
  for (int k = 0; k < n; ++k) urls.push_back(rt::lane_url(url, k));  // a bad URL is a usage error
  std::vector<lcm_t *> lanes;
  auto close_lanes = [&] {
    for (lcm_t *l : lanes) lcm_destroy(l);
    lanes.clear();
  };
  for (const std::string &u : urls) {
    lcm_t *l = lcm_create(u.c_str());
    if (!l) {
      close_lanes();
      throw LogError("cannot open the LCM bus '" + u + "' (udpm needs a multicast route on loopback: scripts/setup)");
    }
    lanes.push_back(l);
  }
  lcm_eventlog_t *log = lcm_eventlog_create(out.c_str(), "w");
  if (!log) {
    const std::string why = std::strerror(errno);
    close_lanes();
    throw LogError("cannot write " + out + ": " + why);
  }
  Recording rec(log, flush_ms, 100LL << 20);
  std::vector<pollfd> fds;
  for (lcm_t *l : lanes) {
    // LCM keeps 30 messages per subscription by default and drops beyond:
    // far more here, so a burst waits for the handler instead.
    lcm_subscription_set_queue_capacity(lcm_subscribe(l, ".*", &Recording::on_event, &rec), 100000);
    fds.push_back(pollfd{lcm_get_fileno(l), POLLIN, 0});
  }
  fds.push_back(pollfd{stop_fd, POLLIN, 0});
  // Until stopped; then what is still arriving, until the bus has been
  // quiet for 100 ms (at most 2 s), so what was sent before the stop is kept.
  constexpr int64_t kQuietNs = 100000000, kDrainMaxNs = 2000000000;
  int64_t stop_at = 0, last_rx = 0;
  for (;;) {
    for (auto &f : fds) f.revents = 0;
    const int r = ::poll(fds.data(), fds.size(), stop_at ? 10 : 200);
    if (r < 0 && errno != EINTR) throw LogError(std::string("poll: ") + std::strerror(errno));
    const int64_t now = rt::now_ns();
    for (size_t i = 0; r > 0 && i < lanes.size(); ++i)
      if (fds[i].revents & POLLIN) {
        lcm_handle(lanes[i]);
        last_rx = now;
      }
    if (!stop_at && rt::stop_requested()) stop_at = now;
    if (stop_at && (now - std::max(stop_at, last_rx) >= kQuietNs || now - stop_at >= kDrainMaxNs)) break;
  }
  close_lanes();
  const bool ok = rec.finish();
  lcm_eventlog_destroy(log);
  if (!ok) {
    std::fprintf(stderr, "d6-log record: cannot write %s (%lld events written)\n", out.c_str(),
                 static_cast<long long>(rec.events()));
    return rt::kExitFailure;
  }
  std::printf("d6-log record: %lld events (%lld bytes) on %d lane%s of %s -> %s\n",
              static_cast<long long>(rec.events()), static_cast<long long>(rec.bytes()), n, n == 1 ? "" : "s",
              url.c_str(), out.c_str());
  if (rec.dropped() > 0) {
    std::fprintf(stderr, "d6-log record: %lld messages dropped (over 100 MB waiting for the disk)\n",
                 static_cast<long long>(rec.dropped()));
    return rt::kExitFailure;
  }
  return rt::kExitOk;
}

// One log of several (two hosts' logs sharing a clock): every whole event of each, ordered by the loggers' time
// (stable: one log's order is kept among equal times), numbered anew.
// Written to FILE.tmp and renamed when complete.
int cmd_merge(const std::vector<std::string> &ins, const std::string &out) {
  std::vector<Event> all;
  for (const auto &path : ins) {
    LogReader log(path);
    Event e;
    while (log.next(e)) all.push_back(e);
    if (log.truncated()) std::fprintf(stderr, "d6-log: %s is truncated: merged up to the cut\n", path.c_str());
  }
  std::stable_sort(all.begin(), all.end(),
                   [](const Event &a, const Event &b) { return a.timestamp_us < b.timestamp_us; });
  const std::string tmp = out + ".tmp";
  lcm_eventlog_t *w = lcm_eventlog_create(tmp.c_str(), "w");
  if (!w) throw LogError("cannot write " + tmp + ": " + std::strerror(errno));
  bool ok = true;
  int64_t n = 0;
  for (const auto &e : all) {  // what LogReader read fits the format's lengths
    if (!write_event(w, n++, e)) {
      ok = false;
      break;
    }
  }
  ok = std::fflush(w->f) == 0 && ok;
  ok = fsync(fileno(w->f)) == 0 && ok;
  lcm_eventlog_destroy(w);
  if (!ok || std::rename(tmp.c_str(), out.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw LogError("cannot write " + out + ": " + why);
  }
  std::printf("d6-log merge: %lld events of %zu logs -> %s\n", static_cast<long long>(n), ins.size(), out.c_str());
  return 0;
}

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
  std::vector<std::string> ins;
  std::string lcm_url = rt::kDefaultLcmUrl;
  int flush_ms = 100;
  auto *rec = app.add_subcommand("record", "record every channel of an LCM bus (all its lanes) into one log, until SIGINT");
  rec->add_option("log", out, "LCM log file to write")->required();
  rec->add_option("--lcm-url", lcm_url, "the bus (default: the runtime's default)");
  rec->add_option("--flush-interval", flush_ms, "flush and sync the file every MS milliseconds (default 100)")
      ->check(CLI::Range(1, 60000));
  auto *mrg = app.add_subcommand("merge", "one log of several (e.g. two hosts' logs), ordered by time");
  mrg->add_option("--out", out, "the merged log to write")->required();
  mrg->add_option("logs", ins, "LCM log files")->required()->check(CLI::ExistingFile);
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
    if (mrg->parsed()) return cmd_merge(ins, out);
    if (rec->parsed()) {
      rt::init_logging("d6-log", "warn");
      return cmd_record(lcm_url, out, flush_ms);
    }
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
  } catch (const rt::BusError &e) {
    std::fprintf(stderr, "d6-log: %s\n", e.what());
    return rt::kExitUsage;
  } catch (const std::exception &e) {
    std::fprintf(stderr, "d6-log: %s\n", e.what());
    return rt::kExitFailure;
  }
  return rt::kExitOk;
}
