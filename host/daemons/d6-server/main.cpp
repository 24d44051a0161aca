// d6-server: pairs a leader with a follower per named session over DDS
// (Security on by default), relays both teleop streams through the network
// emulation, validates and counts, and logs every relayed message per session.
#include <spdlog/spdlog.h>

#include <iostream>

#include "netem/netem.hpp"
#include "runtime/clock.hpp"
#include "runtime/config.hpp"
#include "runtime/process.hpp"
#include "server.hpp"

namespace {
const char *kDefaults = R"(
dds:
  domain: 0            # DDS domain id
  xml: ""              # the server's Cyclone XML (scripts/pki: OUT/server/cyclone.xml)
  insecure: false      # true: no DDS Security (closed lab LAN only)
net:
  profile: local       # Table I: local, good, fair, poor (both directions; a session command switches it)
  seed: 1
  allow_reordering: true
session:
  side_timeout_s: 1.0      # a side silent this long ends its part; the other side is told
  watchdog_timeout_s: 0.25 # samples whose source time is older are dropped (late)
storage:
  dir: d6-server-sessions  # one LCM log per session, DIR/SESSION.lcmlog ("" = none)
  flush_period_s: 0.05     # a kill -9 loses at most this much of the log
  record_video: true       # the session's video frames into DIR/SESSION.avi (MJPG), frame times in the log
video:
  max_bytes: 1048576       # a video frame whose JPEG is larger is dropped (invalid)
)";
}  // namespace

int main(int argc, char **argv) {
  CLI::App app{"d6-server: sessions, relay, network emulation and storage for teleop over DDS"};
  std::string config_path, log_level = "info", xml, net, storage;
  std::vector<std::string> sets;
  bool print_config = false, no_realtime = false, insecure = false;
  long domain = -1;
  long long seed = -1;
  app.add_option("--config", config_path, "YAML config file (keys as in --print-config)")->check(CLI::ExistingFile);
  app.add_option("--set", sets, "override one config key: key=value (repeatable)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn or error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  app.add_flag("--no-realtime", no_realtime, "do not request SCHED_FIFO / mlockall");
  app.add_flag("--print-config", print_config, "print the effective configuration and exit");
  app.add_option("--xml", xml, "the server's Cyclone XML (dds.xml)");
  app.add_option("--domain", domain, "DDS domain id (dds.domain)");
  app.add_option("--net", net, "network emulation profile local|good|fair|poor (net.profile)");
  app.add_option("--seed", seed, "network emulation seed (net.seed)");
  app.add_option("--storage", storage, "folder of the session logs (storage.dir; \"\" = none)");
  app.add_flag("--insecure", insecure, "no DDS Security: only on a closed lab LAN (dds.insecure)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    return app.exit(e) == 0 ? d6::rt::kExitOk : d6::rt::kExitUsage;
  }

  d6::rt::Config cfg(kDefaults);
  d6::server::ServerOptions o;
  try {
    if (!config_path.empty()) cfg.load_file(config_path);
    for (const auto &s : sets) cfg.set(s);
    if (!xml.empty()) cfg.set("dds.xml=\"" + xml + "\"");
    if (domain >= 0) cfg.set("dds.domain=" + std::to_string(domain));
    if (!net.empty()) cfg.set("net.profile=" + net);
    if (seed >= 0) cfg.set("net.seed=" + std::to_string(seed));
    if (app.count("--storage")) cfg.set("storage.dir=\"" + storage + "\"");
    if (insecure) cfg.set("dds.insecure=true");
    o.domain_id = static_cast<uint32_t>(cfg.integer("dds.domain", 0, 230));
    o.xml_path = cfg.str("dds.xml");
    o.insecure = cfg.flag("dds.insecure");
    o.net = cfg.choice("net.profile", {"local", "good", "fair", "poor"});
    o.seed = static_cast<uint64_t>(cfg.integer("net.seed", 0, INT64_MAX));
    o.allow_reordering = cfg.flag("net.allow_reordering");
    o.side_timeout_s = cfg.num_in("session.side_timeout_s", 0.05, 3600);
    o.watchdog_timeout_s = cfg.num_in("session.watchdog_timeout_s", 0.001, 60);
    o.storage_dir = cfg.str("storage.dir");
    o.flush_period_s = cfg.num_in("storage.flush_period_s", 0.0, 0.1);
    o.record_video = cfg.flag("storage.record_video");
    o.video_max_bytes = static_cast<size_t>(cfg.integer("video.max_bytes", 1000, 16000000));
  } catch (const d6::rt::ConfigError &e) {
    std::cerr << "d6-server: " << e.what() << "\n";
    return d6::rt::kExitUsage;
  }
  if (print_config) {
    std::cout << cfg.dump() << "\n";
    return d6::rt::kExitOk;
  }
  d6::rt::init_logging("d6-server", log_level);
  if (o.insecure)
    spdlog::warn("INSECURE: DDS Security is off (--insecure): anyone on this network can join, read and command "
                 "sessions; use only on a closed lab LAN");
  d6::rt::install_stop_handlers();
  d6::rt::apply_realtime(40, !no_realtime);
  std::unique_ptr<d6::server::Server> srv;
  try {
    srv = std::make_unique<d6::server::Server>(o);
  } catch (const std::exception &e) {
    spdlog::error("reason=\"{}\"", e.what());
    // A configuration the server refuses to run with is a usage error.
    return std::string(e.what()).find("DDS Security is on by default") != std::string::npos ||
                   std::string(e.what()).find("--insecure") != std::string::npos
               ? d6::rt::kExitUsage
               : d6::rt::kExitFailure;
  }
  spdlog::info("domain={} secure={} net={} storage={} side_timeout_s={} ready", o.domain_id, srv->secure(), o.net,
               o.storage_dir.empty() ? "none" : o.storage_dir, o.side_timeout_s);
  int64_t next_report = d6::rt::now_ns() + 10000000000LL;
  while (!d6::rt::stop_requested()) {
    srv->step(50000000);
    const int64_t now = d6::rt::now_ns();
    if (now >= next_report) {
      next_report = now + 10000000000LL;
      for (const auto &[name, s] : srv->table().sessions()) {
        const auto *c = srv->counters(name);
        if (c)
          spdlog::info("session={} relayed_setpoints={} relayed_feedback={} relayed_video={} dropped={} lost_netem={} invalid={} "
                       "late={} stale_seq={} unpaired={} no_peer={}",
                       name, c->forwarded[0], c->forwarded[1], c->forwarded[2], c->dropped(), c->lost_netem, c->invalid, c->late,
                       c->stale_seq, c->unpaired, c->no_peer);
      }
    }
  }
  srv->flush();
  for (const auto &[name, s] : srv->table().sessions()) {
    const auto *c = srv->counters(name);
    if (c)
      spdlog::info("session={} final relayed_setpoints={} relayed_feedback={} relayed_video={} dropped={} invalid={} late={} "
                   "stale_seq={} unpaired={} no_peer={} lost_netem={}",
                   name, c->forwarded[0], c->forwarded[1], c->forwarded[2], c->dropped(), c->invalid, c->late, c->stale_seq,
                   c->unpaired, c->no_peer, c->lost_netem);
  }
  spdlog::info("stopped signal={} unknown={}", d6::rt::stop_signal(), srv->unknown());
  return d6::rt::kExitOk;
}
