/// @file fuzz_teleop_dds.cpp
/// Fuzz target: a teleop stream sample from the wire to the node, as
/// TeleopEndpoint::poll_stream (host/teleop/endpoint.cpp) takes it, without
/// a participant: Cyclone's own CDR checks (dds_stream_normalize_data, what
/// the reader runs on every received payload; either byte order, XCDR1 or
/// XCDR2), dds_stream_read into the IDL struct, to_lcm (convert.hpp), the
/// StreamGate (validate.hpp) and the session check. Byte 0 picks the stream
/// (setpoint or feedback); then records, each a time step and either raw
/// CDR bytes or a sample built from the input (any field values) and
/// serialised by Cyclone.
/// Invariants: a payload Cyclone accepts reads back into a sample whose CDR
/// re-encoding reads back the same (round trip); to_dds(to_lcm(x)) == x;
/// only a sample the gate accepts and whose session is ours is delivered,
/// and a delivered one is in range (finite, within the limits), fresh
/// (|now - source| <= timeout) and later than the last delivered (seq);
/// every check is counted once (received = accepted + dropped).
#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/q_protocol.h>

#include <cmath>
#include <cstring>
#include <string>
#include <tuple>
#include <vector>

#include "fuzz.h"
#include "teleop/convert.hpp"
#include "teleop/validate.hpp"
#include "teleop_types.h"

using d6::teleop::StreamGate;
using d6::teleop::Verdict;

namespace {

constexpr const char *kSession = "s1";

// Cyclone's receive-side check + read. False: Cyclone would drop the payload.
template <class DdsT>
bool wire_to_sample(const std::vector<uint8_t> &bytes, bool bswap, uint32_t xcdr, const dds_topic_descriptor_t &desc,
                    DdsT &out) {
  if (bytes.empty() || bytes.size() > UINT32_MAX) return false;
  // Cyclone normalises in place (a byte-swapped payload is swapped where it
  // lies). The payload sits between guard bytes, checked whether Cyclone
  // accepts it or not. Cyclone 0.10.x (Debian's 0.10.2 here; fixed upstream
  // in 11.0, eclipse-cyclonedds PR #1559) checks an XCDR2 8-byte value
  // against its 4-byte alignment instead of its size: a payload cut inside a
  // double passes the check with 4 bytes left (an array of n doubles with 4n
  // left), and is swapped past its end, up to 4 bytes per double of the
  // array (found by this target: 24 for our double[6]; README). So nothing
  // before the payload may change, nothing after it in XCDR1, and nothing
  // beyond that bound in XCDR2; the harness's guard is larger than the bound
  // so the overrun stays inside this buffer (without it, the swap reached the
  // next heap chunk: ASan's allocator CHECK-failed on a byte-reversed chunk
  // header, as libddsc is not instrumented).
  constexpr size_t kGuard = 64;
  constexpr size_t kXcdr2Overrun = 4 * 6;
  constexpr uint8_t kGuardByte = 0xA5;
  std::vector<uint8_t> buf(kGuard + bytes.size() + kGuard, kGuardByte);
  uint8_t *const payload = buf.data() + kGuard;
  std::memcpy(payload, bytes.data(), bytes.size());
  const uint32_t size = static_cast<uint32_t>(bytes.size());
  uint32_t off = 0;
  const bool ok =
      dds_stream_normalize_data(reinterpret_cast<char *>(payload), &off, size, bswap, xcdr, desc.m_ops) != nullptr;
  for (size_t i = 0; i < kGuard; ++i) D6_FUZZ_CHECK(buf[i] == kGuardByte);
  const size_t allowed = (xcdr == CDR_ENC_VERSION_2 && bswap) ? kXcdr2Overrun : 0;
  for (size_t i = kGuard + bytes.size() + allowed; i < buf.size(); ++i) D6_FUZZ_CHECK(buf[i] == kGuardByte);
  if (!ok) return false;
  // The same defect on an accepted payload: one that ends 4 bytes into its
  // last double is accepted, reporting up to 4 bytes more used than it was
  // given. Reading it would read past the payload, so it counts as refused
  // here. Every other accepted payload lies within its bytes.
  if (off > size) {
    D6_FUZZ_CHECK(xcdr == CDR_ENC_VERSION_2 && off - size <= 4);
    return false;
  }
  for (size_t i = kGuard + bytes.size(); i < buf.size(); ++i) D6_FUZZ_CHECK(buf[i] == kGuardByte);
  dds_istream_t is;
  dds_istream_init(&is, off, payload, xcdr);
  std::memset(&out, 0, sizeof out);
  dds_stream_read(&is, reinterpret_cast<char *>(&out), desc.m_ops);
  dds_istream_fini(&is);
  D6_FUZZ_CHECK(std::memchr(out.session, 0, sizeof out.session) != nullptr);  // bounded, terminated
  return true;
}

template <class DdsT>
std::vector<uint8_t> sample_to_wire(const DdsT &s, uint32_t xcdr, const dds_topic_descriptor_t &desc) {
  dds_ostream_t os;
  dds_ostream_init(&os, 0, xcdr);
  dds_stream_write(&os, reinterpret_cast<const char *>(&s), desc.m_ops);
  std::vector<uint8_t> b(os.m_buffer, os.m_buffer + os.m_index);
  dds_ostream_fini(&os);
  return b;
}

bool same(const d6dds_TeleopSetpoint &a, const d6dds_TeleopSetpoint &b) {
  return std::strcmp(a.session, b.session) == 0 && a.seq == b.seq && a.source_time_ns == b.source_time_ns &&
         std::memcmp(a.dx_leader_m_rad, b.dx_leader_m_rad, sizeof a.dx_leader_m_rad) == 0 &&
         std::memcmp(&a.gripper_position_ref_m, &b.gripper_position_ref_m, sizeof(double)) == 0;
}
bool same(const d6dds_TeleopFeedback &a, const d6dds_TeleopFeedback &b) {
  return std::strcmp(a.session, b.session) == 0 && a.seq == b.seq && a.source_time_ns == b.source_time_ns &&
         std::memcmp(a.wrench_ext_n_nm, b.wrench_ext_n_nm, sizeof a.wrench_ext_n_nm) == 0 &&
         std::memcmp(a.follower_tcp_pose_m_rad, b.follower_tcp_pose_m_rad, sizeof a.follower_tcp_pose_m_rad) == 0 &&
         std::memcmp(&a.gripper_force_n, &b.gripper_force_n, sizeof(double)) == 0 &&
         std::memcmp(&a.gripper_position_m, &b.gripper_position_m, sizeof(double)) == 0;
}

bool all_finite(const double *v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}
bool delivered_ok(const d6lcm::teleop_setpoint_t &m, const d6::teleop::Limits &l) {
  return all_finite(m.dx_leader_m_rad, 6) && d6::teleop::setpoint_in_range(m, l) &&
         m.gripper_position_ref_m >= l.gripper_min_m && m.gripper_position_ref_m <= l.gripper_max_m;
}
bool delivered_ok(const d6lcm::teleop_feedback_t &m, const d6::teleop::Limits &l) {
  return all_finite(m.wrench_ext_n_nm, 6) && all_finite(m.follower_tcp_pose_m_rad, 6) &&
         std::isfinite(m.gripper_force_n) && d6::teleop::feedback_in_range(m, l);
}

const char *pick_session(uint8_t b) {
  switch (b % 4) {
    case 0: return kSession;
    case 1: return "s2";
    case 2: return "";
    default: return "abcdefghijklmnopqrstuvwxyz012345";  // 32, the bound
  }
}

// A sample with any field values (the doubles' raw bits from the input).
template <class DdsT>
void fill(DdsT &s, d6_fuzz_in_t *in, int64_t now) {
  std::memset(&s, 0, sizeof s);
  std::strcpy(s.session, pick_session(d6_fuzz_u8(in)));
  const uint8_t how = d6_fuzz_u8(in);
  uint64_t raw = 0;
  d6_fuzz_take(in, &raw, (how & 1) ? 8 : 2);
  s.seq = static_cast<int64_t>(raw);
  if (how & 2) {
    uint64_t t = 0;
    d6_fuzz_take(in, &t, 8);
    s.source_time_ns = static_cast<int64_t>(t);
  } else {
    s.source_time_ns = now - static_cast<int64_t>(static_cast<int16_t>(d6_fuzz_u16(in))) * 10000LL;
  }
  // Every double after the two integers, from the input.
  constexpr size_t first = offsetof(DdsT, source_time_ns) + sizeof(int64_t);
  d6_fuzz_take(in, reinterpret_cast<uint8_t *>(&s) + first, sizeof s - first);
}

template <class DdsT, class LcmT>
void run(d6_fuzz_in_t *in, const dds_topic_descriptor_t &desc) {
  StreamGate gate;
  const d6::teleop::Limits lim;
  int64_t now = 1000000000000LL;
  uint64_t checks = 0;
  int64_t last_delivered = 0, last_delivered_src = INT64_MIN, last_delivered_at = INT64_MIN / 2;
  while (in->n > 0) {
    const uint8_t flags = d6_fuzz_u8(in);
    now += static_cast<int64_t>(d6_fuzz_u8(in)) * 1000000LL;  // 0..255 ms
    const uint32_t xcdr = (flags & 2) ? CDR_ENC_VERSION_2 : CDR_ENC_VERSION_1;
    std::vector<uint8_t> wire;
    bool bswap = false;
    if (flags & 4) {
      DdsT s;
      fill(s, in, now);
      wire = sample_to_wire(s, xcdr, desc);
    } else {
      bswap = (flags & 1) != 0;
      wire.resize(d6_fuzz_u8(in));
      wire.resize(d6_fuzz_take(in, wire.data(), wire.size()));
    }
    DdsT s;
    if (!wire_to_sample(wire, bswap, xcdr, desc, s)) continue;
    // CDR round trip: what was read re-encodes to bytes that read back the same.
    DdsT back;
    D6_FUZZ_CHECK(wire_to_sample(sample_to_wire(s, xcdr, desc), false, xcdr, desc, back));
    D6_FUZZ_CHECK(same(s, back));
    // DDS <-> LCM conversion loses nothing but the session.
    const LcmT m = d6::teleop::to_lcm(s);
    const DdsT again = d6::teleop::to_dds(m, s.session);
    D6_FUZZ_CHECK(same(again, s));
    // The endpoint's rule.
    const bool right_session = std::strncmp(s.session, kSession, 32) == 0;
    const int64_t seq_before = gate.last_seq();
    const Verdict v = right_session ? gate.check(m, now) : gate.refuse();
    ++checks;
    D6_FUZZ_CHECK(d6::teleop::verdict_name(v)[0] != '?');
    if (v == Verdict::kAccepted) D6_FUZZ_CHECK(gate.last_seq() == m.seq);
    if (!right_session) D6_FUZZ_CHECK(v == Verdict::kInvalid && gate.last_seq() == seq_before);
    if (v != Verdict::kAccepted) continue;
    D6_FUZZ_CHECK(delivered_ok(m, lim));
    // Later than the last delivered, unless the sender restarted: the stream
    // was quiet for longer than the timeout and the source time is newer
    // (samples of another session in between do not count as the stream).
    const bool restarted = now - last_delivered_at > gate.timeout_ns() && m.source_time_ns > last_delivered_src;
    D6_FUZZ_CHECK(m.seq > 0 && (m.seq > last_delivered || restarted));
    D6_FUZZ_CHECK(m.source_time_ns >= now - gate.timeout_ns() && m.source_time_ns <= now + gate.timeout_ns());
    last_delivered = m.seq;
    last_delivered_src = m.source_time_ns;
    last_delivered_at = now;
  }
  const d6::teleop::StreamCounters &c = gate.counters();
  D6_FUZZ_CHECK(c.received == checks && c.accepted + c.dropped() == c.received);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  d6_fuzz_in_t in = {data, size};
  if (d6_fuzz_u8(&in) & 1)
    run<d6dds_TeleopFeedback, d6lcm::teleop_feedback_t>(&in, d6dds_TeleopFeedback_desc);
  else
    run<d6dds_TeleopSetpoint, d6lcm::teleop_setpoint_t>(&in, d6dds_TeleopSetpoint_desc);
  return 0;
}

namespace {

// A record of raw CDR: flags, time step, length, bytes.
void put_raw(std::vector<uint8_t> &out, uint8_t flags, uint8_t step_ms, const std::vector<uint8_t> &cdr) {
  out.push_back(flags);
  out.push_back(step_ms);
  out.push_back(static_cast<uint8_t>(cdr.size()));
  out.insert(out.end(), cdr.begin(), cdr.end());
}

}  // namespace

extern "C" void d6_fuzz_seeds(d6_fuzz_seeds_t *sd) {
  const int64_t now = 1000000000000LL;
  for (int stream = 0; stream < 2; ++stream) {
    for (uint32_t xcdr : {CDR_ENC_VERSION_1, CDR_ENC_VERSION_2}) {
      std::vector<uint8_t> in{static_cast<uint8_t>(stream)};
      for (int k = 1; k <= 4; ++k) {
        std::vector<uint8_t> cdr;
        if (stream == 0) {
          d6lcm::teleop_setpoint_t m{};
          m.seq = k;
          m.source_time_ns = now + 20000000LL * k - 5000000LL;
          m.dx_leader_m_rad[0] = 0.01 * k;
          m.dx_leader_m_rad[5] = 0.1;
          m.gripper_position_ref_m = 0.04;
          cdr = sample_to_wire(d6::teleop::to_dds(m, kSession), xcdr, d6dds_TeleopSetpoint_desc);
        } else {
          d6lcm::teleop_feedback_t m{};
          m.seq = k;
          m.source_time_ns = now + 20000000LL * k - 5000000LL;
          m.wrench_ext_n_nm[2] = -3.0;
          m.follower_tcp_pose_m_rad[0] = 0.4;
          m.gripper_force_n = 1.5;
          m.gripper_position_m = 0.03;
          cdr = sample_to_wire(d6::teleop::to_dds(m, k == 3 ? "s2" : kSession), xcdr, d6dds_TeleopFeedback_desc);
        }
        put_raw(in, xcdr == CDR_ENC_VERSION_2 ? 2 : 0, 20, cdr);
      }
      d6_fuzz_emit(sd, in.data(), in.size());
    }
    // Built samples: in range, a duplicate seq, a late one, a far-future one.
    std::vector<uint8_t> built{static_cast<uint8_t>(stream)};
    for (int k = 0; k < 4; ++k) {
      built.insert(built.end(), {4, 20, 0, 0, static_cast<uint8_t>(k == 1 ? 1 : k + 1), 0, 0, 0});
      const size_t doubles = stream == 0 ? 7 : 14;
      for (size_t i = 0; i < doubles * 8; ++i) built.push_back(0);
    }
    built.insert(built.end(), {4, 20, 0, 2, 9, 0, 0x80, 0, 0, 0, 0, 0, 0, 0x80});  // seq 9, source INT64_MIN
    d6_fuzz_emit(sd, built.data(), built.size());
  }
  for (int stream = 0; stream < 2; ++stream) {
    // A restarted sender: seq 10, then 200 ms of another session's seq 50
    // (refused), then seq 3 with a newer source time after 300 ms in all: accepted.
    std::vector<uint8_t> restart{static_cast<uint8_t>(stream)};
    int64_t t = now;
    for (const auto &[step_ms, seq, session] :
         {std::make_tuple(20, 10, kSession), std::make_tuple(200, 50, "s2"), std::make_tuple(100, 3, kSession)}) {
      t += step_ms * 1000000LL;
      std::vector<uint8_t> cdr;
      if (stream == 0) {
        d6lcm::teleop_setpoint_t m{};
        m.seq = seq;
        m.source_time_ns = t - 5000000LL;
        cdr = sample_to_wire(d6::teleop::to_dds(m, session), CDR_ENC_VERSION_1, d6dds_TeleopSetpoint_desc);
      } else {
        d6lcm::teleop_feedback_t m{};
        m.seq = seq;
        m.source_time_ns = t - 5000000LL;
        cdr = sample_to_wire(d6::teleop::to_dds(m, session), CDR_ENC_VERSION_1, d6dds_TeleopFeedback_desc);
      }
      put_raw(restart, 0, static_cast<uint8_t>(step_ms), cdr);
    }
    d6_fuzz_emit(sd, restart.data(), restart.size());
  }
}
