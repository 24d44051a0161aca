// delta6d: owns one CAN port (socketcan:IF or udp:) and the SensorClient of
// one Delta6 node. Publishes every sample as it completes on DELTA6_SAMPLE,
// serves DELTA6_REQUEST with DELTA6_REPLY, counts sequence loss, invalid
// samples and heartbeat loss in HEALTH (1 Hz), and recovers by itself: a port
// that fails is reopened with backoff, a sensor that restarts is picked up.
// See README.md.
#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "can/port.hpp"
#include "can/sensor_client.hpp"
#include "d6lcm/delta6_sample_t.hpp"
#include "d6lcm/sensor_reply_t.hpp"
#include "d6lcm/sensor_request_t.hpp"
#include "runtime/bus.hpp"
#include "runtime/clock.hpp"
#include "runtime/config.hpp"
#include "runtime/health.hpp"
#include "runtime/process.hpp"
#include "runtime/report.hpp"

namespace {

using namespace d6;

const char *kDefaults = R"(
lcm:
  url: ""                    # filled with the runtime default
  prefix: ""                 # prepended to every channel name ("L.", "F.")
channels:
  sample: DELTA6_SAMPLE
  request: DELTA6_REQUEST
  reply: DELTA6_REPLY
  health: HEALTH
can:
  uri: "udp:"                # socketcan:IFNAME or udp:[GROUP][:PORT] (host/can)
  node: 0                    # the sensor's CAN node id 0..15
  reopen_min_s: 0.1          # a failed port is reopened after this, doubling ...
  reopen_max_s: 2.0          # ... up to this
sensor:
  heartbeat_timeout_s: 0.5   # no STATUS (10 Hz) for this long: heartbeat lost
  command_timeout_ms: 200    # wait for the sensor's ACK
realtime:
  priority: 85               # SCHED_FIFO priority where permitted
)";

struct Totals {
  uint64_t samples = 0, invalid = 0, lost = 0, outage_samples = 0, restarts = 0, hb_losses = 0, reopens = 0,
           port_failures = 0, requests = 0, bad_requests = 0;
};

/// Every key read and checked once, before anything runs (errors name the key).
struct Settings {
  std::string ch_sample, ch_request, ch_reply, ch_health, uri, prefix;
  uint8_t node = 0;
  int64_t reopen_min_ns = 0, reopen_max_ns = 0, hb_timeout_ns = 0;
  int cmd_timeout_ms = 200, priority = 85;
  explicit Settings(const rt::Config &cfg) {
    prefix = cfg.str("lcm.prefix");
    ch_sample = prefix + cfg.str("channels.sample");
    ch_request = prefix + cfg.str("channels.request");
    ch_reply = prefix + cfg.str("channels.reply");
    ch_health = prefix + cfg.str("channels.health");
    uri = cfg.str("can.uri");
    node = static_cast<uint8_t>(cfg.integer("can.node", 0, 15));
    reopen_min_ns = static_cast<int64_t>(cfg.num_in("can.reopen_min_s", 0.001, 60) * 1e9);
    reopen_max_ns = static_cast<int64_t>(cfg.num_in("can.reopen_max_s", 0.001, 600) * 1e9);
    if (reopen_max_ns < reopen_min_ns) throw rt::ConfigError("can.reopen_max_s: must be >= can.reopen_min_s");
    hb_timeout_ns = static_cast<int64_t>(cfg.num_in("sensor.heartbeat_timeout_s", 0.05, 60) * 1e9);
    cmd_timeout_ms = static_cast<int>(cfg.integer("sensor.command_timeout_ms", 1, 10000));
    priority = static_cast<int>(cfg.integer("realtime.priority", 1, 99));
  }
};

class Daemon {
 public:
  Daemon(const Settings &st, rt::Bus &bus) : bus_(bus) {
    ch_sample_ = st.ch_sample;
    ch_request_ = st.ch_request;
    ch_reply_ = st.ch_reply;
    uri_ = st.uri;
    node_ = st.node;
    reopen_min_ns_ = st.reopen_min_ns;
    reopen_max_ns_ = st.reopen_max_ns;
    hb_timeout_ns_ = st.hb_timeout_ns;
    cmd_timeout_ms_ = st.cmd_timeout_ms;
    backoff_ns_ = reopen_min_ns_;
    health_ = std::make_unique<rt::HealthPublisher>(bus_, "delta6d", st.ch_health);
    // The published sensor_seq never goes backwards, across sensor restarts and
    // port reopens (bridged: +1) and across delta6d restarts (it starts at the
    // monotonic clock in µs, which outruns any sample rate below 1 MHz).
    next_seq_ = rt::now_ns() / 1000;
    bus_.subscribe<d6lcm::sensor_request_t>(ch_request_, [this](const d6lcm::sensor_request_t &r, const rt::RxMeta &) {
      serve(r);
    });
  }

  /// Opens the port at start. A URI that does not parse (errno 0) or a kernel
  /// without the backend is final (throws); anything else is retried.
  void open_first() {
    if (!try_open(true)) spdlog::warn("event=port state=down uri={} (retrying with backoff)", uri_);
  }

  /// One pass of the loop: frames for up to ~2 ms, requests, heartbeat, health.
  bool pass() {
    const int64_t now = rt::now_ns();
    if (!client_) {
      if (now >= next_open_ns_) try_open(false);
      if (!client_) {
        pollfd p{bus_.fd(), POLLIN, 0};
        const int64_t wait_ms = std::clamp<int64_t>((next_open_ns_ - now) / 1000000, 1, 20);
        ::poll(&p, 1, static_cast<int>(wait_ms));
      }
    }
    if (client_ && client_->poll(2) < 0) {
      ++t_.port_failures;
      spdlog::warn("event=port state=failed uri={} reason=\"{}\" (reopening)", uri_,
                   port_ ? port_->last_error() : std::string("closed"));
      close_port();
      next_open_ns_ = rt::now_ns() + backoff_ns_;
      // An open that fails again before any frame came (e.g. SocketCAN on an
      // interface that is down: ENETDOWN at the first read) backs off too.
      backoff_ns_ = std::min(backoff_ns_ * 2, reopen_max_ns_);
    }
    if (bus_.handle(0) < 0) {
      spdlog::error("event=exit reason=\"LCM receive failed on {}\"", bus_.url());
      return false;
    }
    watch_heartbeat(rt::now_ns());
    publish_health(rt::now_ns(), false);
    return true;
  }

  void publish_health(int64_t now, bool stopping) {
    rt::HealthCounters c;
    c.received = t_.samples;
    c.lost = t_.lost;
    c.invalid = t_.invalid + t_.bad_requests + bus_.stats(ch_request_).malformed;
    c.late = client_ ? client_->stats().late_frames + late_base_ : late_base_;
    int8_t state = d6lcm::node_health_t::STATE_OK;
    std::string why;
    if (stopping) {
      state = d6lcm::node_health_t::STATE_STOPPING;
    } else if (!client_) {
      state = d6lcm::node_health_t::STATE_FAULT;
      why = "port down";
    } else if (client_->protocol_mismatch()) {
      state = d6lcm::node_health_t::STATE_FAULT;
      why = client_->protocol_error();
    } else if (hb_lost_) {
      state = d6lcm::node_health_t::STATE_FAULT;
      why = "no heartbeat from node " + std::to_string(node_);
    } else if (last_sample_ns_ == 0 || now - last_sample_ns_ > hb_timeout_ns_) {
      state = d6lcm::node_health_t::STATE_DEGRADED;
      why = "no samples";
    }
    char detail[400];
    std::snprintf(detail, sizeof detail,
                  "uri=%s node=%u hb_losses=%llu sensor_restarts=%llu outage_samples=%llu port_reopens=%llu "
                  "requests=%llu%s%s",
                  uri_.c_str(), node_, static_cast<unsigned long long>(t_.hb_losses),
                  static_cast<unsigned long long>(t_.restarts), static_cast<unsigned long long>(t_.outage_samples),
                  static_cast<unsigned long long>(t_.reopens), static_cast<unsigned long long>(t_.requests),
                  why.empty() ? "" : " reason=", why.empty() ? "" : ("\"" + why + "\"").c_str());
    health_->maybe_publish(now, c, state, detail, stopping);
  }

  const Totals &totals() const { return t_; }

 private:
  bool try_open(bool first) {
    try {
      port_ = can::open_port(uri_);
    } catch (const can::PortError &e) {
      if (first && (e.error_number() == 0 || e.error_number() == EAFNOSUPPORT)) throw;
      if (first || backoff_ns_ == reopen_min_ns_)
        spdlog::warn("event=port state=down uri={} reason=\"{}\"", uri_, e.what());
      next_open_ns_ = rt::now_ns() + backoff_ns_;
      backoff_ns_ = std::min(backoff_ns_ * 2, reopen_max_ns_);
      return false;
    }
    client_ = std::make_unique<can::SensorClient>(*port_, node_);
    client_->on_message([this](const d6_can_msg_t &m, int64_t t) {
      backoff_ns_ = reopen_min_ns_;  // the port works: the next failure retries soon again
      const bool stream = m.type >= D6_CAN_MSG_FORCE && m.type <= D6_CAN_MSG_FD_RAW;
      if (stream && !in_sample_) {
        in_sample_ = true;
        first_frame_ns_ = t;
      }
    });
    client_->on_sample([this](const can::Sample &s) { on_sample(s); });
    rebase_ = true;
    opened_ns_ = rt::now_ns();
    if (!first) ++t_.reopens;
    spdlog::info("event=port state=open uri={} node={} can_fd={}", uri_, node_, port_->fd_capable() ? "yes" : "no");
    return true;
  }

  void close_port() {
    if (client_) {
      late_base_ += client_->stats().late_frames;
      lost_seen_ = 0;
      restarts_seen_ = 0;
    }
    client_.reset();
    port_.reset();
    hb_lost_ = false;
  }

  void on_sample(const can::Sample &s) {
    const can::ClientStats &st = client_->stats();
    const bool outage = last_sample_ns_ != 0 && s.t_ns - last_sample_ns_ > hb_timeout_ns_;
    const uint64_t lost = st.lost_samples - lost_seen_;
    lost_seen_ = st.lost_samples;
    const bool restarted = st.seq_restarts != restarts_seen_;
    restarts_seen_ = st.seq_restarts;
    if (restarted || outage) {
      if (restarted) ++t_.restarts;
      t_.outage_samples += lost;  // a gap across an outage or a restart is not sequence loss
      spdlog::info("event=stream state=resumed node={} gap_ms={:.1f} restart={}", node_,
                   last_sample_ns_ ? static_cast<double>(s.t_ns - last_sample_ns_) * 1e-6 : 0.0,
                   restarted ? "yes" : "no");
    } else if (!rebase_) {
      t_.lost += lost;
    }
    const int64_t seq = (rebase_ || restarted || outage) ? next_seq_ : next_seq_ - 1 + static_cast<int64_t>(s.seq - last_client_seq_);
    rebase_ = false;
    last_client_seq_ = s.seq;
    next_seq_ = seq + 1;
    last_sample_ns_ = s.t_ns;

    d6lcm::delta6_sample_t m{};
    m.t_ns = s.t_ns;
    m.sensor_t_ns = in_sample_ ? first_frame_ns_ : s.t_ns;
    in_sample_ = false;
    m.sensor_seq = seq;
    m.node = s.node;
    m.status = s.status;
    bool finite = true;
    for (int i = 0; i < 6; ++i) {
      m.wrench_tcp_n_nm[i] = s.wrench[static_cast<size_t>(i)];
      m.pose_tcp_m_rad[i] = s.pose[static_cast<size_t>(i)];
      finite = finite && std::isfinite(m.wrench_tcp_n_nm[i]) && std::isfinite(m.pose_tcp_m_rad[i]);
    }
    m.valid = s.valid && s.complete && finite;
    ++t_.samples;
    if (!m.valid) ++t_.invalid;
    if (m.valid != last_valid_) {
      if (m.valid)
        spdlog::info("event=samples state=valid node={}", node_);
      else
        spdlog::warn("event=samples state=invalid node={} status=0x{:02x} complete={} (published flagged)", node_,
                     s.status, s.complete ? "yes" : "no");
      last_valid_ = m.valid;
    }
    bus_.publish(ch_sample_, m);
  }

  void watch_heartbeat(int64_t now) {
    if (!client_) return;
    const int64_t age = client_->heartbeat_age_ns(now);
    const bool stale = age < 0 ? now - opened_ns_ > hb_timeout_ns_ : age > hb_timeout_ns_;
    if (stale && !hb_lost_) {
      ++t_.hb_losses;
      spdlog::warn("event=heartbeat state=lost node={} age_ms={}", node_, age < 0 ? -1 : age / 1000000);
    } else if (!stale && hb_lost_) {
      spdlog::info("event=heartbeat state=back node={} firmware={}.{} reboots={}", node_,
                   client_->heartbeat().info.fw_major, client_->heartbeat().info.fw_minor,
                   client_->stats().reboots);
    }
    hb_lost_ = stale;
  }

  void serve(const d6lcm::sensor_request_t &r) {
    ++t_.requests;
    d6lcm::sensor_reply_t rep{};
    rep.request_id = r.request_id;
    can::CommandResult res;
    bool bad = false;
    std::string why;
    if (!client_) {
      res.error = can::CommandError::Closed;
    } else {
      switch (r.op) {
        case d6lcm::sensor_request_t::OP_TARE: res = client_->tare(cmd_timeout_ms_); break;
        case d6lcm::sensor_request_t::OP_CLEAR_TARE: res = client_->clear_tare(cmd_timeout_ms_); break;
        case d6lcm::sensor_request_t::OP_QUERY: res = client_->query(cmd_timeout_ms_); break;
        case d6lcm::sensor_request_t::OP_SET_STREAM:
          if (r.rate_hz < 1 || r.rate_hz > 65535 || r.content < 1 || r.content > static_cast<int32_t>(D6_CAN_CONTENT_ALL) ||
              (r.layout != 0 && r.layout != 1)) {
            bad = true;
            why = "set stream: rate_hz 1..65535, content 1..7 (D6_CAN_CONTENT_* bits), layout 0 or 1";
          } else {
            res = client_->set_stream(static_cast<uint16_t>(r.rate_hz), static_cast<uint8_t>(r.content),
                                      r.layout ? D6_CAN_LAYOUT_FD : D6_CAN_LAYOUT_CLASSIC, cmd_timeout_ms_);
          }
          break;
        default:
          bad = true;
          why = "unknown op " + std::to_string(r.op);
      }
    }
    if (bad) {
      ++t_.bad_requests;
      res.error = can::CommandError::BadArgument;
    }
    rep.ok = res.ok();
    // error_code: 0 ok; a NACK: the sensor's code (1..255); else -(CommandError).
    rep.error_code = res.ok() ? 0 : res.error == can::CommandError::Nack ? res.nack : -static_cast<int32_t>(res.error);
    rep.detail = res.detail;
    rep.message = res.ok() ? "" : bad ? why : res.message();
    rep.t_ns = rt::now_ns();
    bus_.publish(ch_reply_, rep);
    spdlog::info("event=request id={} op={} ok={} error_code={} detail={} latency_us={}", r.request_id, r.op,
                 rep.ok ? "yes" : "no", rep.error_code, rep.detail, res.latency_ns / 1000);
  }

  rt::Bus &bus_;
  std::string ch_sample_, ch_request_, ch_reply_, uri_;
  uint8_t node_ = 0;
  int64_t reopen_min_ns_ = 0, reopen_max_ns_ = 0, hb_timeout_ns_ = 0;
  int cmd_timeout_ms_ = 200;
  std::unique_ptr<rt::HealthPublisher> health_;
  std::unique_ptr<can::Port> port_;
  std::unique_ptr<can::SensorClient> client_;
  int64_t next_open_ns_ = 0, backoff_ns_ = 0, opened_ns_ = 0;
  bool hb_lost_ = false, rebase_ = true, in_sample_ = false, last_valid_ = true;
  int64_t first_frame_ns_ = 0, last_sample_ns_ = 0, next_seq_ = 1;
  uint64_t last_client_seq_ = 0, lost_seen_ = 0, restarts_seen_ = 0, late_base_ = 0;
  Totals t_;
};

}  // namespace

int main(int argc, char **argv) {
  CLI::App app{"delta6d: owns one CAN port and one Delta6 sensor; publishes DELTA6_SAMPLE, serves DELTA6_REQUEST "
               "with DELTA6_REPLY (channels prefixed by lcm.prefix)"};
  rt::CommonOptions co;
  rt::add_common_options(app, co);
  std::string can_uri, node;
  app.add_option("--can", can_uri, "CAN port: socketcan:IFNAME or udp:[GROUP][:PORT] (can.uri)");
  app.add_option("--node", node, "sensor CAN node id 0..15 (can.node)");
  const int pr = rt::parse_command_line(app, argc, argv, "delta6d");
  if (pr >= 0) return pr;
  try {
    rt::Config cfg([] {
      std::string y = kDefaults;
      const std::string key = "url: \"\"";
      y.replace(y.find(key), key.size(), std::string("url: \"") + rt::kDefaultLcmUrl + "\"");
      return y;
    }());
    rt::load_config(cfg, co);
    if (!can_uri.empty()) cfg.set("can.uri=\"" + can_uri + "\"");
    if (!node.empty()) cfg.set("can.node=" + node);
    const Settings st(cfg);
    if (co.print_config) {
      std::printf("%s\n", cfg.dump().c_str());
      return rt::kExitOk;
    }
    rt::init_logging("delta6d", co.log_level);
    rt::install_stop_handlers();
    std::unique_ptr<rt::Bus> bus;
    try {
      bus = std::make_unique<rt::Bus>(cfg.str("lcm.url"));
    } catch (const rt::BusError &e) {
      spdlog::error("event=exit reason=\"{}\"", e.what());
      return rt::kExitFailure;
    }
    Daemon d(st, *bus);
    try {
      d.open_first();
    } catch (const can::PortError &e) {
      if (e.error_number() == 0) throw rt::ConfigError(std::string("can.uri: ") + e.what());
      spdlog::error("event=exit reason=\"{}\"", e.what());
      return rt::kExitFailure;
    }
    spdlog::info("event=start lcm_url={} can={} node={} prefix=\"{}\"", bus->url(), st.uri, st.node, st.prefix);
    rt::apply_realtime(st.priority, !co.no_realtime);
    rt::RunReport report("delta6d");  // --stats: wall and CPU time from here
    while (!rt::stop_requested())
      if (!d.pass()) return rt::kExitFailure;
    d.publish_health(rt::now_ns(), true);
    const Totals &t = d.totals();
    spdlog::info("event=stop signal={} samples={} invalid={} lost={} hb_losses={} sensor_restarts={} port_reopens={}",
                 rt::stop_signal(), t.samples, t.invalid, t.lost, t.hb_losses, t.restarts, t.reopens);
    if (!co.stats_path.empty()) {
      report.value("samples", static_cast<double>(t.samples));
      report.value("lost", static_cast<double>(t.lost));
      if (!report.write(co.stats_path)) spdlog::warn("event=stats reason=\"cannot write {}\"", co.stats_path);
    }
    return rt::kExitOk;
  } catch (const rt::ConfigError &e) {
    std::fprintf(stderr, "delta6d: %s\n", e.what());
    return rt::kExitUsage;
  }
}
