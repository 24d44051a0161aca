// delta6d-probe: the LCM side of delta6d for a guest test (guest/interop.sh).
// Until SIGTERM/SIGINT (at most --seconds) it listens on DELTA6_SAMPLE,
// DELTA6_REPLY and delta6d's HEALTH; from --tare-at on it sends a tare request
// on DELTA6_REQUEST, again every 0.5 s until an ok reply (delta6d may not
// have its port yet). It prints one line per HEALTH message and per reply
// (flushed, so that the caller can wait for them), and at the end a summary:
//   health t=S state=N received=N lost=N detail="..."
//   reply id=N ok=0|1 error_code=N t=S
//   summary samples=N valid=N after_reply=N tared_after_reply=N seq_backwards=N
//           longest_gap_s=S gap_at_s=S samples_after_gap=N states=N,N,...
// after_reply: samples that delta6d received after it published the first ok
// reply (their t_ns later than the reply's: all of them come from frames after
// the sensor's ACK, so all should be flagged tared). By time, not by arrival
// order: the samples and the reply travel on different LCM lanes (ports), so
// one published before the reply may arrive after it.
// Times are seconds since the probe started (CLOCK_MONOTONIC). The caller
// checks the figures (what it does to the bus meanwhile is its business).
// Exit 0 when it ran, 1 on bad options or a bus that does not open.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "d6lcm/delta6_sample_t.hpp"
#include "d6lcm/node_health_t.hpp"
#include "d6lcm/sensor_reply_t.hpp"
#include "d6lcm/sensor_request_t.hpp"
#include "runtime/bus.hpp"
#include "runtime/clock.hpp"
#include "runtime/process.hpp"

namespace {

constexpr uint8_t kStatusTared = 0x08;  // D6_CAN_ST_TARED

using ull = unsigned long long;
using ll = long long;

int usage() {
  std::fprintf(stderr,
               "usage: delta6d-probe --lcm-url URL --seconds S --tare-at S [--prefix P]\n");
  return 1;
}

}  // namespace

int main(int argc, char **argv) {
  std::string url, prefix;
  double seconds = 0, tare_at = -1;
  for (int i = 1; i < argc; ++i) {
    const bool has = i + 1 < argc;
    if (std::strcmp(argv[i], "--lcm-url") == 0 && has) {
      url = argv[++i];
    } else if (std::strcmp(argv[i], "--seconds") == 0 && has) {
      seconds = std::atof(argv[++i]);
    } else if (std::strcmp(argv[i], "--tare-at") == 0 && has) {
      tare_at = std::atof(argv[++i]);
    } else if (std::strcmp(argv[i], "--prefix") == 0 && has) {
      prefix = argv[++i];
    } else {
      return usage();
    }
  }
  if (url.empty() || seconds <= 0 || seconds > 600 || tare_at < 0 || tare_at >= seconds) {
    return usage();
  }

  std::unique_ptr<d6::rt::Bus> bus;
  try {
    bus = std::make_unique<d6::rt::Bus>(url);
  } catch (const std::exception &e) {
    std::fprintf(stderr, "delta6d-probe: %s\n", e.what());
    return 1;
  }
  d6::rt::install_stop_handlers();
  const int64_t t0 = d6::rt::now_ns();
  const auto rel = [t0](int64_t t) { return static_cast<double>(t - t0) * 1e-9; };

  uint64_t samples = 0, valid = 0, after_reply = 0, tared_after = 0, backwards = 0;
  uint64_t after_gap = 0;
  int64_t last_seq = 0, last_t = 0, gap_ns = 0, gap_at = 0;
  bool replied = false;
  int64_t reply_t_ns = 0;  // delta6d's publish time of the first ok reply
  std::vector<int> states;
  using d6::rt::RxMeta;
  bus->subscribe<d6lcm::delta6_sample_t>(
      prefix + "DELTA6_SAMPLE", [&](const d6lcm::delta6_sample_t &m, const RxMeta &meta) {
        if (samples > 0 && m.sensor_seq <= last_seq) ++backwards;
        if (samples > 0 && meta.arrival_ns - last_t > gap_ns) {
          gap_ns = meta.arrival_ns - last_t;
          gap_at = last_t;
          after_gap = 0;
        }
        ++after_gap;
        ++samples;
        if (m.valid) ++valid;
        const bool after = replied && m.t_ns > reply_t_ns;
        if (after) ++after_reply;
        if (after && (m.status & kStatusTared)) ++tared_after;
        last_seq = m.sensor_seq;
        last_t = meta.arrival_ns;
      });
  bus->subscribe<d6lcm::sensor_reply_t>(
      prefix + "DELTA6_REPLY", [&](const d6lcm::sensor_reply_t &m, const RxMeta &meta) {
        std::printf("reply id=%lld ok=%d error_code=%d t=%.3f%s%s\n", static_cast<ll>(m.request_id),
                    m.ok ? 1 : 0, m.error_code, rel(meta.arrival_ns),
                    m.message.empty() ? "" : " message=", m.message.c_str());
        if (m.request_id >= 1 && m.ok && !replied) {
          replied = true;
          reply_t_ns = m.t_ns;
        }
      });
  bus->subscribe<d6lcm::node_health_t>(
      prefix + "HEALTH", [&](const d6lcm::node_health_t &m, const RxMeta &meta) {
        if (m.node != "delta6d") return;
        std::printf("health t=%.3f state=%d received=%lld lost=%lld detail=\"%s\"\n",
                    rel(meta.arrival_ns), m.state, static_cast<ll>(m.received),
                    static_cast<ll>(m.lost), m.detail.c_str());
        if (states.empty() || states.back() != m.state) states.push_back(m.state);
      });

  const int64_t end = t0 + static_cast<int64_t>(seconds * 1e9);
  int64_t next_tare = t0 + static_cast<int64_t>(tare_at * 1e9);
  int64_t request_id = 0;
  for (int64_t now = d6::rt::now_ns(); now < end && !d6::rt::stop_requested();
       now = d6::rt::now_ns()) {
    if (!replied && now >= next_tare && request_id < 200) {
      d6lcm::sensor_request_t r{};
      r.t_ns = now;
      r.request_id = ++request_id;
      r.op = d6lcm::sensor_request_t::OP_TARE;
      bus->publish(prefix + "DELTA6_REQUEST", r);
      next_tare = now + 500000000;
    }
    if (bus->handle(20) < 0 && !d6::rt::stop_requested()) {
      std::fprintf(stderr, "delta6d-probe: LCM receive failed\n");
      return 1;
    }
    std::fflush(stdout);
  }
  std::string st;
  for (int s : states) st += (st.empty() ? "" : ",") + std::to_string(s);
  std::printf("summary samples=%llu valid=%llu after_reply=%llu tared_after_reply=%llu "
              "seq_backwards=%llu longest_gap_s=%.3f gap_at_s=%.3f samples_after_gap=%llu "
              "states=%s\n",
              static_cast<ull>(samples), static_cast<ull>(valid), static_cast<ull>(after_reply),
              static_cast<ull>(tared_after), static_cast<ull>(backwards),
              static_cast<double>(gap_ns) * 1e-9, samples ? rel(gap_at) : 0.0,
              static_cast<ull>(after_gap), st.empty() ? "none" : st.c_str());
  return 0;
}
