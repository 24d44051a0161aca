/// @file fuzz_lite6.cpp
/// Fuzz target: the Lite6 controller protocol decoders (host/arm/lite6/
/// protocol.cpp): command responses and requests split off a byte stream,
/// report packets (real / normal / rich) whole and through ReportFramer, and
/// the version reply. Byte 0 picks the decoder and the report kind.
/// Invariants: a split frame re-encodes to exactly the bytes it used, and
/// frames tile the stream; a decoded report has state <= 9, mode <= 11,
/// every float field finite, sensitivities <= 5, and re-encodes to the same
/// field bytes; a rejected report leaves the caller's Report untouched (no
/// half-decoded value reaches the driver); the framer stops at the first
/// malformed packet, every packet it yields has the stream's size, and the
/// bytes it took plus those it holds are those pushed.
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz.h"
#include "lite6/protocol.hpp"

using namespace d6::lite6;

namespace {

template <size_t N>
bool finite_all(const std::array<float, N> &a) {
  for (float v : a)
    if (!std::isfinite(v)) return false;
  return true;
}

// Bytes of a report that carry decoded fields (after the size field).
size_t field_bytes(ReportKind kind) {
  switch (kind) {
    case ReportKind::kReal: return kReportRealSize;
    case ReportKind::kNormal: return kReportNormalSize;
    case ReportKind::kRich: return 147;  // ... + device type, axis count
  }
  return 0;
}

bool same(const Report &a, const Report &b) {
  // Bitwise: NaN torques must survive as they came.
  return a.state == b.state && a.mode == b.mode && a.cmd_num == b.cmd_num &&
         std::memcmp(a.joints_rad.data(), b.joints_rad.data(), sizeof a.joints_rad) == 0 &&
         std::memcmp(a.pose_mm_rad.data(), b.pose_mm_rad.data(), sizeof a.pose_mm_rad) == 0 &&
         std::memcmp(a.torques_nm.data(), b.torques_nm.data(), sizeof a.torques_nm) == 0 &&
         a.brake_bits == b.brake_bits && a.enable_bits == b.enable_bits && a.error_code == b.error_code &&
         a.warn_code == b.warn_code &&
         std::memcmp(a.tcp_offset.data(), b.tcp_offset.data(), sizeof a.tcp_offset) == 0 &&
         std::memcmp(a.payload.data(), b.payload.data(), sizeof a.payload) == 0 &&
         a.collision_sens == b.collision_sens && a.teach_sens == b.teach_sens &&
         std::memcmp(a.gravity.data(), b.gravity.data(), sizeof a.gravity) == 0 && a.device_type == b.device_type &&
         a.axis_count == b.axis_count;
}

Report sentinel() {
  Report r;
  r.state = 0xEE;
  r.mode = 0xEE;
  r.cmd_num = 0xBEEF;
  r.pose_mm_rad.fill(-12345.0f);
  return r;
}

void check_report(const Report &r, ReportKind kind) {
  D6_FUZZ_CHECK(r.state <= kStateMax && r.mode <= kModeMax);
  D6_FUZZ_CHECK(finite_all(r.pose_mm_rad) && finite_all(r.joints_rad) && finite_all(r.torques_nm));
  if (kind != ReportKind::kReal)
    D6_FUZZ_CHECK(r.collision_sens <= 5 && r.teach_sens <= 5 && finite_all(r.tcp_offset) && finite_all(r.payload) &&
                  finite_all(r.gravity));
}

void fuzz_frames(const uint8_t *p, size_t n, bool responses) {
  size_t pos = 0;
  while (pos < n) {
    size_t used = 0;
    std::string err;
    FrameStatus s;
    std::vector<uint8_t> again;
    if (responses) {
      Response r;
      s = decode_response(p + pos, n - pos, &r, &used, &err);
      if (s == FrameStatus::kOk) {
        D6_FUZZ_CHECK(used >= kResponseHeader && used <= n - pos && r.data.size() == used - kResponseHeader);
        again = encode_response(r);
      }
    } else {
      Request r;
      s = decode_request(p + pos, n - pos, &r, &used, &err);
      if (s == FrameStatus::kOk) {
        D6_FUZZ_CHECK(used >= kRequestHeader && used <= n - pos && r.params.size() == used - kRequestHeader);
        again = encode_request(r);
      }
    }
    if (s == FrameStatus::kMalformed) {
      D6_FUZZ_CHECK(!err.empty());
      return;
    }
    if (s == FrameStatus::kIncomplete) {
      D6_FUZZ_CHECK(used == 0 && err.empty());
      return;
    }
    D6_FUZZ_CHECK(again.size() == used && std::memcmp(again.data(), p + pos, used) == 0);
    pos += used;
  }
}

void fuzz_report(const uint8_t *p, size_t n, ReportKind kind, size_t expected) {
  Report r = sentinel();
  std::string err;
  const ReportError e = decode_report(p, n, kind, expected, &r, &err);
  D6_FUZZ_CHECK(report_error_name(e) != nullptr);
  if (e != ReportError::kNone) {
    D6_FUZZ_CHECK(!err.empty() && same(r, sentinel()));
    return;
  }
  check_report(r, kind);
  D6_FUZZ_CHECK(n == (expected ? expected : n) && report_size_valid(kind, n));
  const std::vector<uint8_t> again = encode_report(r, kind);
  const size_t fields = field_bytes(kind);
  D6_FUZZ_CHECK(again.size() >= fields && n >= fields);
  D6_FUZZ_CHECK(std::memcmp(again.data() + 4, p + 4, fields - 4) == 0);
  Report back = sentinel();
  D6_FUZZ_CHECK(decode_report(again.data(), again.size(), kind, 0, &back, nullptr) == ReportError::kNone);
  D6_FUZZ_CHECK(same(back, r));
}

void fuzz_framer(d6_fuzz_in_t *in, ReportKind kind) {
  ReportFramer f(kind);
  size_t pushed = 0, taken = 0, packets = 0;
  while (in->n > 0) {
    uint8_t chunk[300];
    const size_t want = d6_fuzz_u16(in) % sizeof chunk;
    const size_t k = d6_fuzz_take(in, chunk, want);
    f.push(chunk, k);
    pushed += k;
    for (;;) {
      Report r = sentinel();
      ReportError why = ReportError::kNone;
      std::string err;
      const FrameStatus s = f.next(&r, &why, &err);
      if (s == FrameStatus::kIncomplete) {
        D6_FUZZ_CHECK(same(r, sentinel()));
        break;
      }
      if (s == FrameStatus::kMalformed) {
        D6_FUZZ_CHECK(why != ReportError::kNone && !err.empty() && same(r, sentinel()));
        return;  // the stream cannot be trusted any more: the client drops it
      }
      check_report(r, kind);
      D6_FUZZ_CHECK(report_size_valid(kind, f.packet_size()));
      taken += f.packet_size();
      ++packets;
    }
    D6_FUZZ_CHECK(taken + f.pending() == pushed);
  }
  (void)packets;
}

void fuzz_version(const uint8_t *p, size_t n) {
  Version v;
  std::string err;
  if (!parse_version(p, n, &v, &err)) {
    D6_FUZZ_CHECK(!err.empty());
    return;
  }
  D6_FUZZ_CHECK(v.major >= 0 && v.minor >= 0 && v.patch >= 0);
  D6_FUZZ_CHECK(v.ge(v.major, v.minor, v.patch));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  d6_fuzz_in_t in = {data, size};
  const uint8_t sel = d6_fuzz_u8(&in);
  const ReportKind kind = static_cast<ReportKind>((sel >> 4) % 3);
  switch (sel & 0x07) {
    case 0: fuzz_frames(in.p, in.n, true); break;
    case 1: fuzz_frames(in.p, in.n, false); break;
    case 2: fuzz_report(in.p, in.n, kind, 0); break;
    case 3: fuzz_report(in.p, in.n, kind, (sel & 0x08) ? in.n : kReportRealFtSize); break;
    case 4:
    case 5: fuzz_framer(&in, kind); break;
    default: fuzz_version(in.p, in.n); break;
  }
  return 0;
}

extern "C" void d6_fuzz_seeds(d6_fuzz_seeds_t *sd) {
  auto emit = [sd](uint8_t sel, const std::vector<uint8_t> &body) {
    std::vector<uint8_t> v{sel};
    v.insert(v.end(), body.begin(), body.end());
    d6_fuzz_emit(sd, v.data(), v.size());
  };
  // Command frames: a servo request and its response, back to back.
  Request rq;
  rq.tid = 7;
  rq.reg = kRegServoCartesian;
  rq.params = params_servo_cartesian({200.0f, 0.0f, 150.0f, 3.14f, 0.0f, 0.0f}, 100.0f, 2000.0f, 0.0f);
  std::vector<uint8_t> reqs = encode_request(rq);
  rq.tid = next_tid(rq.tid);
  rq.reg = kRegToolGpioWrite16;
  rq.params = params_tool_gpio_write16(kToolGpioDigitalOut, tool_digital_word(0, true), false, 0);
  const std::vector<uint8_t> r2 = encode_request(rq);
  reqs.insert(reqs.end(), r2.begin(), r2.end());
  emit(1, reqs);
  Response rs;
  rs.tid = 7;
  rs.reg = kRegGetPosition;
  rs.status = kStatusWarning;
  for (float v : {200.0f, 0.0f, 150.0f, 3.14f, 0.0f, 0.0f}) put_f32_le(rs.data, v);
  std::vector<uint8_t> resps = encode_response(rs);
  rs.reg = kRegGetVersion;
  rs.status = 0;
  rs.data = encode_version("6,9,LI1006B2XX,AC1303C2XX,v2.3.0");
  const std::vector<uint8_t> r3 = encode_response(rs);
  resps.insert(resps.end(), r3.begin(), r3.end());
  emit(0, resps);
  emit(6, encode_version("6,9,LI1006B2XX,AC1303C2XX,v2.3.0"));
  // Reports of each kind, whole and as a stream of three.
  Report r;
  r.state = kStateReady;
  r.mode = kModeServo;
  r.cmd_num = 3;
  for (size_t i = 0; i < 7; ++i) r.joints_rad[i] = 0.1f * static_cast<float>(i);
  r.pose_mm_rad = {200.0f, -10.0f, 150.0f, 3.14f, 0.0f, 0.5f};
  r.collision_sens = 3;
  r.teach_sens = 2;
  r.axis_count = 6;
  r.device_type = kLite6Type;
  for (int k = 0; k < 3; ++k) {
    const ReportKind kind = static_cast<ReportKind>(k);
    const std::vector<uint8_t> one = encode_report(r, kind);
    emit(static_cast<uint8_t>(2 | (k << 4)), one);
    std::vector<uint8_t> stream;
    for (int i = 0; i < 3; ++i) {
      const size_t chunk = 50 + 40 * static_cast<size_t>(i);
      stream.push_back(static_cast<uint8_t>(chunk));
      stream.push_back(0);
      stream.insert(stream.end(), one.begin(), one.end());
    }
    emit(static_cast<uint8_t>(4 | (k << 4)), stream);
  }
}
