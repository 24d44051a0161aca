/// @file fuzz_udp_client.cpp
/// Fuzz target: the udp bus datagram decode (host/can/udp_bus.cpp) and the
/// sensor client (host/can/sensor_client.cpp) fed what it yields. The input is
/// a sequence of records, each an arrival-time step and one of:
///   datagram bytes (any), decoded as the port decodes them;
///   a well-formed stream sample (any node, counter, layout, content, parts),
///   so that the assembly and the sequence logic are reached deeply;
///   a STATUS with any rate and uptime; a flush.
/// Invariants: a datagram that decodes re-encodes to the same bytes; every
/// frame is counted exactly once (handled, other node, not Delta6,
/// malformed); delivered samples' counters only grow between restarts; a
/// valid sample's values are finite; the lost-sample count never exceeds what
/// the elapsed time allows at the highest rate seen (SensorClient: Sequence).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "can/sensor_client.hpp"
#include "can/udp_bus.hpp"
#include "fuzz.h"

using d6::can::Sample;
using d6::can::SensorClient;
using d6::can::TimedFrame;
using d6::can::UdpBusPort;

namespace {

// The client needs a port (it sets its filters there); frames are handed to
// it directly. One private bus per process, opened once.
d6::can::Port &port() {
  static std::unique_ptr<d6::can::Port> p = [] {
    const int n = 30000 + static_cast<int>(getpid() % 15000);
    try {
      return d6::can::open_port("udp:239.255.7.7:" + std::to_string(n));
    } catch (const d6::can::PortError &e) {
      std::fprintf(stderr, "fuzz_udp_client: cannot open a udp bus (%s): skipped\n", e.what());
      std::exit(77);
    }
  }();
  return *p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  d6_fuzz_in_t in = {data, size};
  const uint8_t node = d6_fuzz_u8(&in) & 0x0FU;
  SensorClient client(port(), node);
  std::vector<Sample> got;
  client.on_sample([&got](const Sample &s) { got.push_back(s); });
  int64_t t = 1000000000LL;
  uint64_t fed = 0;
  // Loss bound: every step may lose (elapsed + 20 ms) × rate × 1.1 + 2; summed
  // over the frames fed, at the highest rate the client has been told.
  double max_rate = D6_CAN_RATE_MAX_HZ, elapsed_s = 0.0;
  uint64_t restarts = 0;
  bool have_prev = false;  // a sample delivered since the last reboot / restart
  uint64_t prev_seq = 0;
  while (in.n > 0) {
    const uint8_t kind = d6_fuzz_u8(&in);
    const uint16_t dt_us = d6_fuzz_u16(&in);
    const int64_t dt = (kind & 0x80U) ? static_cast<int64_t>(dt_us) * 1000000LL  // up to 65 s
                                      : static_cast<int64_t>(dt_us) * 1000LL;
    t += dt;
    elapsed_s += static_cast<double>(dt) * 1e-9;
    std::vector<TimedFrame> frames;
    switch (kind & 0x03U) {
      case 0: {  // a datagram
        uint8_t buf[UdpBusPort::kHeaderBytes + 64 + 8];
        const size_t n = std::min<size_t>(d6_fuzz_u8(&in), sizeof buf);
        const size_t k = d6_fuzz_take(&in, buf, n);
        TimedFrame tf;
        uint32_t sender = 0, seq = 0;
        if (!UdpBusPort::decode(buf, k, tf.frame, sender, seq)) break;
        uint8_t re[sizeof buf];
        const size_t m = UdpBusPort::encode(tf.frame, sender, seq, re, sizeof re);
        D6_FUZZ_CHECK(m == k && std::memcmp(re, buf, k) == 0);
        tf.source = sender;
        frames.push_back(tf);
        break;
      }
      case 1: {  // a well-formed sample, some of its frames
        d6_can_sample_t s{};
        s.seq = (kind & 0x40U) ? d6_fuzz_u32(&in) : d6_fuzz_u8(&in);
        s.status = static_cast<uint8_t>(d6_fuzz_u8(&in) & ~D6_CAN_ST_SATURATED);
        for (int i = 0; i < 3; ++i) {
          s.force[i] = static_cast<int16_t>(d6_fuzz_u16(&in));
          s.moment[i] = static_cast<int16_t>(d6_fuzz_u16(&in));
        }
        const uint8_t content = static_cast<uint8_t>(1U + d6_fuzz_u8(&in) % 7U);
        const auto layout = (kind & 0x20U) ? D6_CAN_LAYOUT_FD : D6_CAN_LAYOUT_CLASSIC;
        const uint8_t parts = d6_fuzz_u8(&in), src = d6_fuzz_u8(&in) & 0x03U;
        d6_can_frame_t fr[D6_CAN_MAX_FRAMES_PER_SAMPLE];
        const size_t n = d6_can_pack_sample((kind & 0x10U) ? static_cast<uint8_t>(node ^ 1U) : node,
                                            &s, content, layout, fr, D6_CAN_MAX_FRAMES_PER_SAMPLE);
        for (size_t i = 0; i < n; ++i) {
          if (((parts >> i) & 1U) == 0) continue;
          TimedFrame tf;
          tf.frame = fr[i];
          tf.source = src;
          frames.push_back(tf);
        }
        break;
      }
      case 2: {  // STATUS
        d6_can_status_t st{};
        st.streaming = true;
        st.content = static_cast<uint8_t>(1U + d6_fuzz_u8(&in) % 7U);
        st.rate_hz = d6_fuzz_u16(&in);
        st.uptime_s = d6_fuzz_u16(&in);
        st.layout = (kind & 0x20U) ? D6_CAN_LAYOUT_FD : D6_CAN_LAYOUT_CLASSIC;
        TimedFrame tf;
        if (d6_can_pack_status(node, &st, &tf.frame) == D6_CAN_OK) frames.push_back(tf);
        break;
      }
      default:
        client.flush();
        break;
    }
    for (TimedFrame &tf : frames) {
      tf.t_ns = t;
      const size_t before = got.size();
      const uint64_t lost0 = client.stats().lost_samples;
      client.handle(tf);
      ++fed;
      max_rate = std::max<double>(max_rate, client.heartbeat().status.rate_hz);
      const double loss_budget =
          (elapsed_s + 0.02 * static_cast<double>(fed)) * max_rate * 1.1 + 2.0 * static_cast<double>(fed);
      const auto &st = client.stats();
      D6_FUZZ_CHECK(st.frames + st.other_nodes + st.not_delta6 + st.malformed == fed);
      D6_FUZZ_CHECK(static_cast<double>(st.lost_samples) <= loss_budget);
      D6_FUZZ_CHECK(st.lost_samples >= lost0);
      const uint64_t r = st.seq_restarts + st.reboots;
      // A reboot or restart seen in this frame: the counter may start afresh;
      // what this frame delivered is the sample before it.
      const bool fresh = r != restarts;
      restarts = r;
      if (fresh) have_prev = false;
      for (size_t k = before; k < got.size(); ++k) {
        const Sample &s = got[k];
        if (have_prev && !fresh) D6_FUZZ_CHECK(s.seq > prev_seq);
        have_prev = !fresh;
        prev_seq = s.seq;
        if (s.valid) {
          for (double v : s.wrench) D6_FUZZ_CHECK(std::isfinite(v));
          for (double v : s.pose) D6_FUZZ_CHECK(std::isfinite(v));
        }
      }
    }
  }
  client.flush();
  return 0;
}

extern "C" void d6_fuzz_seeds(d6_fuzz_seeds_t *sd) {
  // A classic and an FD stream of 300 samples at 1 kHz with STATUS, a gap, a
  // duplicate and a reordered pair; and datagrams as the port sends them.
  for (int fd = 0; fd < 2; ++fd) {
    std::vector<uint8_t> b = {0};
    auto rec = [&b](uint8_t kind, uint16_t dt_us) {
      b.push_back(kind);
      b.push_back(static_cast<uint8_t>(dt_us));
      b.push_back(static_cast<uint8_t>(dt_us >> 8));
    };
    rec(static_cast<uint8_t>(2U | (fd ? 0x20U : 0U)), 0);
    b.insert(b.end(), {2, 0xE8, 0x03, 10, 0});  // wrench+pose, 1000 Hz, uptime 10
    for (uint32_t k = 0; k < 300; ++k) {
      uint32_t seq = k < 100 ? k : k + 40;  // 40 lost
      if (k == 150 || k == 151) seq = k == 150 ? 191 : 190;  // reordered
      rec(static_cast<uint8_t>(1U | (fd ? 0x60U : 0U)), 1000);
      for (int i = 0; i < (fd ? 4 : 1); ++i) b.push_back(static_cast<uint8_t>(seq >> (8 * i)));
      b.push_back(0);
      for (int i = 0; i < 12; ++i) b.push_back(static_cast<uint8_t>(k * 7 + i));
      b.push_back(2);                     // content wrench+pose
      b.push_back(k == 200 ? 0x07 : 0x0F);  // a part missing once
      b.push_back(1);                     // source
    }
    rec(3, 0);
    d6_fuzz_emit(sd, b.data(), b.size());
  }
  std::vector<uint8_t> b = {5};
  for (uint32_t k = 0; k < 20; ++k) {
    d6_can_vec3_t v{};
    v.seq = static_cast<uint8_t>(k);
    v.v[0] = static_cast<int16_t>(100 * k);
    d6_can_frame_t f;
    if (d6_can_pack_vec3(k % 2 ? D6_CAN_MSG_MOMENT : D6_CAN_MSG_FORCE, 5, &v, &f) != D6_CAN_OK)
      continue;
    uint8_t dg[UdpBusPort::kHeaderBytes + 64];
    const size_t n = UdpBusPort::encode(f, 0xABCD0000U, k, dg, sizeof dg);
    b.push_back(0);
    b.push_back(0xF4);
    b.push_back(0x01);  // 500 µs
    b.push_back(static_cast<uint8_t>(n));
    b.insert(b.end(), dg, dg + n);
  }
  d6_fuzz_emit(sd, b.data(), b.size());
}
