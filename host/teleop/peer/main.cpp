// d6-teleop-peer: one side of a teleop session over DDS through d6-server,
// without the robot: it streams setpoints (leader) or feedback (follower) at a
// rate, takes the other stream through TeleopEndpoint (validation, counters),
// records the one-way delay of every sample it takes (source time → arrival,
// CLOCK_MONOTONIC: the sides must share a clock, as on one host or across
// network namespaces), and writes what it saw as JSON. Tests and benchmarks
// use it as the two sides; the nodes use TeleopEndpoint directly.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <vector>

#include "runtime/clock.hpp"
#include "runtime/process.hpp"
#include "teleop/endpoint.hpp"
#include "teleop/topics.hpp"
#include "teleop_types.h"

namespace {

using d6::teleop::Role;
using d6::teleop::TeleopEndpoint;

struct DelayStats {
  std::vector<int64_t> delay_ns;  // first arrival of each seq
  std::vector<bool> seen;
  int64_t min_seq = std::numeric_limits<int64_t>::max(), max_seq = 0;
  uint64_t duplicates = 0;
  void add(int64_t seq, int64_t src, int64_t arr) {
    if (seq <= 0 || seq > 100000000) return;
    if (static_cast<size_t>(seq) >= seen.size()) seen.resize(static_cast<size_t>(seq) * 2 + 1, false);
    if (seen[static_cast<size_t>(seq)]) {
      ++duplicates;
      return;
    }
    seen[static_cast<size_t>(seq)] = true;
    min_seq = std::min(min_seq, seq);
    max_seq = std::max(max_seq, seq);
    delay_ns.push_back(arr - src);
  }
  nlohmann::json json() const {
    nlohmann::json j;
    const size_t n = delay_ns.size();
    j["unique"] = n;
    j["duplicates"] = duplicates;
    if (n == 0) return j;
    double sum = 0, sq = 0;
    for (int64_t d : delay_ns) sum += static_cast<double>(d);
    const double mean = sum / static_cast<double>(n);
    for (int64_t d : delay_ns) sq += (static_cast<double>(d) - mean) * (static_cast<double>(d) - mean);
    std::vector<int64_t> s = delay_ns;
    std::sort(s.begin(), s.end());
    auto q = [&](double p) { return s[std::min(n - 1, static_cast<size_t>(p * static_cast<double>(n - 1) + 0.5))]; };
    const int64_t span = max_seq - min_seq + 1;
    j["min_seq"] = min_seq;
    j["max_seq"] = max_seq;
    j["loss"] = span > 0 ? 1.0 - static_cast<double>(n) / static_cast<double>(span) : 0.0;
    j["delay_mean_ms"] = mean / 1e6;
    j["delay_std_ms"] = n > 1 ? std::sqrt(sq / static_cast<double>(n - 1)) / 1e6 : 0.0;
    j["delay_p50_us"] = static_cast<double>(q(0.50)) / 1e3;
    j["delay_p99_us"] = static_cast<double>(q(0.99)) / 1e3;
    j["delay_max_us"] = static_cast<double>(s.back()) / 1e3;
    return j;
  }
};

}  // namespace

int main(int argc, char **argv) {
  CLI::App app{"d6-teleop-peer: one side of a teleop session over DDS through d6-server (for tests and benchmarks)"};
  std::string role_s = "leader", session = "s1", xml, json_path, bad, command, log_level = "info";
  unsigned domain = 0;
  double rate_hz = 50, duration_s = 5, linger_s = 0.5, wait_paired_s = 10, command_at_s = 0, timeout_s = 0.25;
  double warmup_s = 0;
  int depth = 1;
  bool no_wait = false, try_foreign = false, insecure = false, realtime = false;
  app.add_option("--role", role_s, "leader or follower")->check(CLI::IsMember({"leader", "follower"}));
  app.add_option("--session", session, "session name");
  app.add_option("--xml", xml, "the role's Cyclone XML (from scripts/pki)");
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0u, 230u));
  app.add_option("--rate", rate_hz, "stream rate, Hz")->check(CLI::Range(1.0, 5000.0));
  app.add_option("--duration", duration_s, "seconds of streaming")->check(CLI::Range(0.0, 3600.0));
  app.add_option("--linger", linger_s, "seconds of receiving after the stream")->check(CLI::Range(0.0, 60.0));
  app.add_option("--wait-paired", wait_paired_s, "seconds to wait for the session to pair before streaming")
      ->check(CLI::Range(0.0, 600.0));
  app.add_option("--warmup", warmup_s, "delay statistics ignore samples sent in the first S seconds of streaming")
      ->check(CLI::Range(0.0, 600.0));
  app.add_flag("--no-wait", no_wait, "stream at once, paired or not");
  app.add_option("--depth", depth, "keep-last depth of the stream reader (1: latest wins)")->check(CLI::Range(1, 64));
  app.add_option("--timeout", timeout_s, "watchdog timeout: older source times are dropped, s");
  app.add_option("--bad", bad, "every 10th sample is bad: nan, range, old, dup")
      ->check(CLI::IsMember({"nan", "range", "old", "dup"}));
  app.add_option("--command", command, "send a session command: stop or net:PROFILE");
  app.add_option("--command-at", command_at_s, "seconds into the stream to send --command");
  app.add_flag("--try-foreign", try_foreign,
               "try to create the other role's stream writer (setpoint <-> feedback) and report what DDS said");
  app.add_flag("--realtime", realtime, "SCHED_FIFO + mlockall (as the nodes run), where permitted");
  app.add_flag("--insecure", insecure, "no DDS Security (closed lab LAN only)");
  app.add_option("--json", json_path, "write the statistics here at exit");
  app.add_option("--log-level", log_level, "trace..error");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    return app.exit(e) == 0 ? d6::rt::kExitOk : d6::rt::kExitUsage;
  }
  d6::rt::init_logging("d6-teleop-peer", log_level);
  d6::rt::install_stop_handlers();
  const Role role = role_s == "leader" ? Role::kLeader : Role::kFollower;
  // Before the participant: Cyclone's threads inherit the scheduling policy.
  if (realtime) d6::rt::apply_realtime(40, true);

  nlohmann::json out;
  out["role"] = role_s;
  out["session"] = session;
  d6::teleop::EndpointOptions o;
  o.domain_id = domain;
  o.xml_path = xml;
  o.session = session;
  o.stream_depth = depth;
  o.insecure = insecure;
  o.watchdog_timeout_s = timeout_s;
  std::unique_ptr<TeleopEndpoint> ep;
  try {
    ep = std::make_unique<TeleopEndpoint>(role, o);
  } catch (const std::exception &e) {
    spdlog::error("reason=\"{}\"", e.what());
    out["error"] = e.what();
    if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
    return d6::rt::kExitFailure;
  }
  if (insecure)
    spdlog::warn("INSECURE: DDS Security is off (--insecure): use only on a closed lab LAN");
  spdlog::info("role={} session={} domain={} secure={} guid={}", role_s, session, domain,
               ep->participant().secure(), d6::teleop::guid_hex(ep->participant().guid()));

  if (try_foreign) {
    // The other role's "up" stream: the permissions must refuse it.
    const dds_entity_t pp = ep->participant().handle();
    const bool leader = role == Role::kLeader;
    dds_entity_t t = dds_create_topic(pp, leader ? &d6dds_TeleopFeedback_desc : &d6dds_TeleopSetpoint_desc,
                                      leader ? d6::teleop::kTopicFeedbackUp : d6::teleop::kTopicSetpointUp,
                                      nullptr, nullptr);
    dds_entity_t w = t;
    if (t > 0) {
      d6::teleop::Qos pq(dds_create_qos());
      dds_qset_partition1(pq.get(), session.c_str());
      const dds_entity_t pub = dds_create_publisher(pp, pq.get(), nullptr);
      w = pub > 0 ? dds_create_writer(pub, t, nullptr, nullptr) : pub;
    }
    out["foreign_writer"] = w > 0 ? "created" : dds_strretcode(w);
    spdlog::info("foreign writer: {}", out["foreign_writer"].get<std::string>());
  }

  DelayStats stats;
  int64_t stats_from_ns = INT64_MAX;  // set when streaming starts
  ep->set_observer([&](int64_t seq, int64_t src, int64_t arr) {
    if (src >= stats_from_ns) stats.add(seq, src, arr);
  });
  std::vector<std::string> reasons;
  auto spin = [&](int64_t now) {
    const std::string before = ep->session().status_reason + "|" + ep->session().reply_reason;
    ep->spin(now);
    const auto &v = ep->session();
    if (v.status_reason + "|" + v.reply_reason != before) {
      spdlog::info("session state={} paired={} status=\"{}\" reply=\"{}\"", static_cast<int>(v.state), v.paired,
                   v.status_reason, v.reply_reason);
      if (!v.status_reason.empty() &&
          (reasons.empty() || reasons.back() != v.status_reason))
        reasons.push_back(v.status_reason);
    }
  };
  auto drain = [&]() {
    if (role == Role::kLeader)
      ep->poll_feedback([](const d6lcm::teleop_feedback_t &, int64_t) {});
    else
      ep->poll_setpoint([](const d6lcm::teleop_setpoint_t &, int64_t) {});
  };

  // Wait for the pairing.
  const int64_t t0 = d6::rt::now_ns();
  bool paired = false;
  while (!d6::rt::stop_requested()) {
    const int64_t now = d6::rt::now_ns();
    spin(now);
    if (ep->session().paired) {
      paired = true;
      break;
    }
    if (no_wait || now - t0 > static_cast<int64_t>(wait_paired_s * 1e9)) break;
    ep->wait_stream(DDS_MSECS(10));
    drain();
  }
  out["paired_after_s"] = paired ? static_cast<double>(d6::rt::now_ns() - t0) / 1e9 : -1.0;

  // Stream, receive, then linger.
  const int64_t period = static_cast<int64_t>(1e9 / rate_hz);
  const int64_t start = d6::rt::now_ns();
  stats_from_ns = start + static_cast<int64_t>(warmup_s * 1e9);
  const int64_t stream_end = start + static_cast<int64_t>(duration_s * 1e9);
  const int64_t end = stream_end + static_cast<int64_t>(linger_s * 1e9);
  int64_t next = start, seq = 0;
  uint64_t sent = 0;
  bool command_sent = command.empty();
  while (!d6::rt::stop_requested()) {
    int64_t now = d6::rt::now_ns();
    if (now >= end) break;
    if (now >= next && now < stream_end) {
      ++seq;
      int64_t s = seq, src = now;
      const bool make_bad = !bad.empty() && seq % 10 == 0;
      if (make_bad && bad == "dup") s = seq - 1;
      if (make_bad && bad == "old") src = now - 2 * static_cast<int64_t>(timeout_s * 1e9);
      const double v = make_bad && bad == "nan" ? std::nan("") : make_bad && bad == "range" ? 1e6 : 0.001;
      if (role == Role::kLeader) {
        d6lcm::teleop_setpoint_t m{};
        m.seq = s;
        m.source_time_ns = src;
        m.dx_leader_m_rad[0] = v;
        m.gripper_position_ref_m = 0.02;
        ep->send_setpoint(m);
      } else {
        d6lcm::teleop_feedback_t m{};
        m.seq = s;
        m.source_time_ns = src;
        m.wrench_ext_n_nm[2] = v;
        m.follower_tcp_pose_m_rad[2] = 0.3;
        m.gripper_position_m = 0.02;
        ep->send_feedback(m);
      }
      ++sent;
      next += period;
      if (next < now) next = now + period;  // never a burst
    }
    if (!command_sent && now - start >= static_cast<int64_t>(command_at_s * 1e9)) {
      command_sent = true;
      if (command == "stop")
        ep->send_command(d6dds_CMD_STOP);
      else if (command.rfind("net:", 0) == 0)
        ep->send_command(d6dds_CMD_SET_NET, command.substr(4));
      spdlog::info("command sent: {}", command);
    }
    spin(now);
    now = d6::rt::now_ns();
    // Until the next send while streaming, then until the end (never a busy loop:
    // at SCHED_FIFO that would starve the server on a small machine).
    const int64_t wait = std::max<int64_t>(0, (now < stream_end ? std::min(next, end) : end) - now);
    if (ep->wait_stream(std::min<int64_t>(wait, DDS_MSECS(5)))) drain();
  }
  drain();

  const auto &c = ep->rx_counters();
  const auto &v = ep->session();
  out["sent"] = sent;
  out["rx"] = {{"received", c.received}, {"accepted", c.accepted}, {"invalid", c.invalid},
               {"late", c.late},         {"stale_seq", c.stale_seq}};
  out["raw"] = stats.json();
  out["session_view"] = {{"have_status", v.have_status}, {"state", static_cast<int>(v.state)},
                         {"paired", v.paired},           {"net", v.net},
                         {"status_reason", v.status_reason}, {"have_reply", v.have_reply},
                         {"accepted", v.accepted},       {"reply_reason", v.reply_reason}};
  out["status_reasons"] = reasons;
  out["write_errors"] = ep->write_errors();
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
  spdlog::info("sent={} received={} accepted={} unique={}", sent, c.received, c.accepted, stats.delay_ns.size());
  return d6::rt::kExitOk;
}
