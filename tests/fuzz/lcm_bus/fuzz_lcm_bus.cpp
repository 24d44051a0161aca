/// @file fuzz_lcm_bus.cpp
/// Fuzz target: the runtime Bus's receive path (host/runtime/bus.hpp) for
/// every d6lcm type, through LCM's in-process memq:// provider (the same
/// lcm_handle -> typed subscription -> decode path as udpm, no network).
/// One subscription per type, each on its own channel. The input is a
/// sequence of records: a type, whether to prefix a fingerprint (the type's
/// own or another type's, so decoding gets past the hash), and the bytes,
/// published raw on that type's channel and dispatched.
/// Invariants: each message is counted exactly once, as received or as
/// malformed; the handler runs exactly for the received ones, on its own
/// channel; what it sees re-encodes to exactly the bytes published (decode
/// -> encode round trip); a message of another type never reaches it.
#include <array>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "d6lcm/arm_command_t.hpp"
#include "d6lcm/arm_state_t.hpp"
#include "d6lcm/delta6_sample_t.hpp"
#include "d6lcm/gripper_command_t.hpp"
#include "d6lcm/gripper_state_t.hpp"
#include "d6lcm/node_health_t.hpp"
#include "d6lcm/sensor_reply_t.hpp"
#include "d6lcm/sensor_request_t.hpp"
#include "d6lcm/server_relay_t.hpp"
#include "d6lcm/sim_arm_reply_t.hpp"
#include "d6lcm/sim_arm_request_t.hpp"
#include "d6lcm/sim_truth_t.hpp"
#include "d6lcm/teleop_feedback_t.hpp"
#include "d6lcm/teleop_setpoint_t.hpp"
#include "fuzz.h"
#include "runtime/bus.hpp"

namespace {

struct Chan {
  std::string name;
  int64_t hash = 0;
  uint64_t published = 0;
  uint64_t handled = 0;
  std::vector<uint8_t> last;      ///< the bytes just published
  std::vector<uint8_t> example;   ///< a default message's encoding (seeds)
};

template <class T>
std::vector<uint8_t> encode(const T &m) {
  std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()));
  D6_FUZZ_CHECK(m.encode(b.data(), 0, static_cast<int>(b.size())) == static_cast<int>(b.size()));
  return b;
}

struct World {
  d6::rt::Bus bus{"memq://"};
  std::vector<Chan> chans;

  template <class T>
  void add(const T &example) {
    const size_t i = chans.size();
    chans.push_back(Chan{"FUZZ_" + std::to_string(i), T::getHash(), 0, 0, {}, encode(example)});
    bus.subscribe<T>(chans.back().name, [this, i](const T &m, const d6::rt::RxMeta &meta) {
      Chan &c = chans[i];
      D6_FUZZ_CHECK(meta.channel == c.name);
      ++c.handled;
      D6_FUZZ_CHECK(encode(m) == c.last);
    });
  }

  World() {
    chans.reserve(16);
    d6lcm::arm_state_t as{};
    as.fault_code = 3;
    as.fault_text = "joint 2 over-current";
    d6lcm::node_health_t nh{};
    nh.node = "delta6d";
    nh.detail = "ok";
    d6lcm::sensor_reply_t sr{};
    sr.message = "NACK rate";
    d6lcm::server_relay_t rl{};
    rl.session = "s1";
    rl.net = "poor";
    d6lcm::sim_truth_t st{};
    st.side = "leader";
    d6lcm::sim_arm_reply_t ar{};
    ar.arm = as;
    add(d6lcm::arm_command_t{});
    add(as);
    add(d6lcm::delta6_sample_t{});
    add(d6lcm::gripper_command_t{});
    add(d6lcm::gripper_state_t{});
    add(nh);
    add(sr);
    add(d6lcm::sensor_request_t{});
    add(rl);
    add(ar);
    add(d6lcm::sim_arm_request_t{});
    add(st);
    add(d6lcm::teleop_feedback_t{});
    add(d6lcm::teleop_setpoint_t{});
  }
};

World &world() {
  static World w;
  return w;
}

void put_hash(std::vector<uint8_t> &b, int64_t h) {
  for (int i = 7; i >= 0; --i) b.push_back(static_cast<uint8_t>(static_cast<uint64_t>(h) >> (8 * i)));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  World &w = world();
  d6_fuzz_in_t in = {data, size};
  const size_t nt = w.chans.size();
  while (in.n > 0) {
    const uint8_t sel = d6_fuzz_u8(&in);
    Chan &c = w.chans[(sel & 0x0FU) % nt];
    std::vector<uint8_t> msg;
    if (sel & 0x10U) put_hash(msg, (sel & 0x20U) ? w.chans[((sel & 0x0FU) + 1) % nt].hash : c.hash);
    const size_t want = d6_fuzz_u16(&in) % 1024U;
    const size_t at = msg.size();
    msg.resize(at + want);
    msg.resize(at + d6_fuzz_take(&in, msg.data() + at, want));
    const d6::rt::ChannelStats before = w.bus.stats(c.name);
    const uint64_t handled = c.handled;
    c.last = msg;
    D6_FUZZ_CHECK(w.bus.publish_raw(c.name, msg.data(), static_cast<unsigned>(msg.size())) == 0);
    ++c.published;
    int calls = 0;
    for (int k = 0; k < 4 && calls == 0; ++k) {
      const int r = w.bus.handle(0);
      D6_FUZZ_CHECK(r >= 0);
      calls += r;
      if (w.bus.stats(c.name).malformed != before.malformed) break;
    }
    const d6::rt::ChannelStats &after = w.bus.stats(c.name);
    // Counted once, as one or the other; the handler ran iff received.
    D6_FUZZ_CHECK((after.received - before.received) + (after.malformed - before.malformed) == 1);
    D6_FUZZ_CHECK(c.handled - handled == after.received - before.received);
    D6_FUZZ_CHECK(static_cast<uint64_t>(calls) == c.handled - handled);
    D6_FUZZ_CHECK(after.received + after.malformed == c.published);
    // Another type's fingerprint never reaches this channel's handler.
    if (msg.size() >= 8 && (sel & 0x30U) == 0x30U && w.chans[((sel & 0x0FU) + 1) % nt].hash != c.hash)
      D6_FUZZ_CHECK(after.malformed - before.malformed == 1);
  }
  return 0;
}

extern "C" void d6_fuzz_seeds(d6_fuzz_seeds_t *sd) {
  const World &w = world();
  std::vector<uint8_t> all;
  for (size_t i = 0; i < w.chans.size(); ++i) {
    const std::vector<uint8_t> &b = w.chans[i].example;
    std::vector<uint8_t> rec{static_cast<uint8_t>(i), static_cast<uint8_t>(b.size() & 0xFF),
                             static_cast<uint8_t>(b.size() >> 8)};
    rec.insert(rec.end(), b.begin(), b.end());
    d6_fuzz_emit(sd, rec.data(), rec.size());
    all.insert(all.end(), rec.begin(), rec.end());
    // The body alone, behind the type's own fingerprint (the fuzzer edits fields).
    std::vector<uint8_t> body{static_cast<uint8_t>(0x10 | i), static_cast<uint8_t>((b.size() - 8) & 0xFF),
                              static_cast<uint8_t>((b.size() - 8) >> 8)};
    body.insert(body.end(), b.begin() + 8, b.end());
    d6_fuzz_emit(sd, body.data(), body.size());
  }
  d6_fuzz_emit(sd, all.data(), all.size());
  // A string length of 0 in arm_state_t.fault_text (index 1): must be dropped, not crash.
  std::vector<uint8_t> b = w.chans[1].example;
  const size_t text = b.size() - (4 + std::strlen("joint 2 over-current") + 1);
  b.resize(text);
  b.insert(b.end(), {0, 0, 0, 0});
  std::vector<uint8_t> rec{1, static_cast<uint8_t>(b.size() & 0xFF), static_cast<uint8_t>(b.size() >> 8)};
  rec.insert(rec.end(), b.begin(), b.end());
  d6_fuzz_emit(sd, rec.data(), rec.size());
}
