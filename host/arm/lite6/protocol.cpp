#include "lite6/protocol.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace d6::lite6 {

void put_u16_be(std::vector<uint8_t> &out, uint16_t v) {
  out.push_back(static_cast<uint8_t>(v >> 8));
  out.push_back(static_cast<uint8_t>(v));
}
void put_u32_be(std::vector<uint8_t> &out, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<uint8_t>(v >> s));
}
void put_f32_le(std::vector<uint8_t> &out, float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  for (int s = 0; s < 32; s += 8) out.push_back(static_cast<uint8_t>(u >> s));
}
uint16_t get_u16_be(const uint8_t *p) { return static_cast<uint16_t>((p[0] << 8) | p[1]); }
uint32_t get_u32_be(const uint8_t *p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}
float get_f32_le(const uint8_t *p) {
  const uint32_t u = uint32_t{p[0]} | (uint32_t{p[1]} << 8) | (uint32_t{p[2]} << 16) | (uint32_t{p[3]} << 24);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

std::vector<uint8_t> encode_request(const Request &r) {
  std::vector<uint8_t> out;
  out.reserve(kRequestHeader + r.params.size());
  put_u16_be(out, r.tid);
  put_u16_be(out, r.protocol);
  put_u16_be(out, static_cast<uint16_t>(1 + r.params.size()));
  out.push_back(r.reg);
  out.insert(out.end(), r.params.begin(), r.params.end());
  return out;
}

std::vector<uint8_t> encode_response(const Response &r) {
  std::vector<uint8_t> out;
  out.reserve(kResponseHeader + r.data.size());
  put_u16_be(out, r.tid);
  put_u16_be(out, r.protocol);
  put_u16_be(out, static_cast<uint16_t>(2 + r.data.size()));
  out.push_back(r.reg);
  out.push_back(r.status);
  out.insert(out.end(), r.data.begin(), r.data.end());
  return out;
}

/// Common framing: 6-byte header, then `length` bytes of which the first
/// `min_body` are fixed fields.
static FrameStatus split(const uint8_t *buf, size_t len, size_t min_body, size_t *body_len, std::string *error) {
  if (len < 6) return FrameStatus::kIncomplete;
  const size_t n = get_u16_be(buf + 4);
  if (n < min_body) {
    if (error) *error = "length field " + std::to_string(n) + " < " + std::to_string(min_body);
    return FrameStatus::kMalformed;
  }
  if (len < 6 + n) return FrameStatus::kIncomplete;
  *body_len = n;
  return FrameStatus::kOk;
}

FrameStatus decode_request(const uint8_t *buf, size_t len, Request *out, size_t *used, std::string *error) {
  size_t n = 0;
  const FrameStatus s = split(buf, len, 1, &n, error);
  if (s != FrameStatus::kOk) return s;
  out->tid = get_u16_be(buf);
  out->protocol = get_u16_be(buf + 2);
  out->reg = buf[6];
  out->params.assign(buf + 7, buf + 6 + n);
  *used = 6 + n;
  return FrameStatus::kOk;
}

FrameStatus decode_response(const uint8_t *buf, size_t len, Response *out, size_t *used, std::string *error) {
  size_t n = 0;
  const FrameStatus s = split(buf, len, 2, &n, error);
  if (s != FrameStatus::kOk) return s;
  out->tid = get_u16_be(buf);
  out->protocol = get_u16_be(buf + 2);
  out->reg = buf[6];
  out->status = buf[7];
  out->data.assign(buf + 8, buf + 6 + n);
  *used = 6 + n;
  return FrameStatus::kOk;
}

std::vector<uint8_t> params_servo_cartesian(const std::array<float, 6> &pose_mm_rad, float speed, float acc,
                                            float tool_frame) {
  std::vector<uint8_t> p;
  p.reserve(36);
  for (float v : pose_mm_rad) put_f32_le(p, v);
  put_f32_le(p, speed);
  put_f32_le(p, acc);
  put_f32_le(p, tool_frame);
  return p;
}

std::vector<uint8_t> params_tool_gpio_write16(uint16_t addr, float value, bool with_sync, uint8_t sync) {
  std::vector<uint8_t> p;
  p.push_back(kToolGpioHostId);
  put_u16_be(p, addr);
  put_f32_le(p, value);
  if (with_sync) p.push_back(sync);
  return p;
}

uint16_t tool_digital_word(int ionum, bool on) {
  // Output n (0 or 1) is bit n of the value with its write-enable in bit 8+n.
  const unsigned b = ionum == 1 ? 1u : 0u;
  return static_cast<uint16_t>((1u << (8 + b)) | (on ? (1u << b) : 0u));
}

std::string error_text(int code) {
  switch (code) {
    case 0: return "no error";
    case 1: return "emergency stop (1)";
    case 22: return "self-collision (22)";
    case 23: return "joint angle limit exceeded (23)";
    case 24: return "speed limit exceeded (24)";
    case 31: return "collision detected (31)";
    case 35: return "safety boundary limit (35)";
    case 60: return "linear speed exceeded in servo mode (60)";
    default: return "controller error " + std::to_string(code);
  }
}

bool Version::ge(int ma, int mi, int pa) const {
  if (major != ma) return major > ma;
  if (minor != mi) return minor > mi;
  return patch >= pa;
}

bool parse_version(const uint8_t *data, size_t len, Version *out, std::string *error) {
  std::string s(reinterpret_cast<const char *>(data), len);
  const size_t nul = s.find('\0');
  if (nul != std::string::npos) s.resize(nul);
  Version v;
  v.raw = s;
  // axis,type,armSN,boxSN,vX.Y.Z
  std::vector<std::string> f;
  size_t start = 0;
  for (;;) {
    const size_t c = s.find(',', start);
    f.push_back(s.substr(start, c == std::string::npos ? std::string::npos : c - start));
    if (c == std::string::npos) break;
    start = c + 1;
  }
  if (f.size() < 5) {
    if (error) *error = "version '" + s + "': expected axis,type,armSN,boxSN,vX.Y.Z";
    return false;
  }
  char *end = nullptr;
  v.axis = static_cast<int>(std::strtol(f[0].c_str(), &end, 10));
  const bool axis_ok = !f[0].empty() && *end == '\0';
  v.type = static_cast<int>(std::strtol(f[1].c_str(), &end, 10));
  const bool type_ok = !f[1].empty() && *end == '\0';
  v.arm_sn = f[2];
  v.box_sn = f[3];
  const std::string &ver = f[4];
  const size_t vpos = ver.find_first_of("vV");
  int ma = 0, mi = 0, pa = 0;
  if (!axis_ok || !type_ok || vpos == std::string::npos ||
      std::sscanf(ver.c_str() + vpos + 1, "%d.%d.%d", &ma, &mi, &pa) != 3 || ma < 0 || mi < 0 || pa < 0) {
    if (error) *error = "version '" + s + "': expected axis,type,armSN,boxSN,vX.Y.Z";
    return false;
  }
  v.major = ma;
  v.minor = mi;
  v.patch = pa;
  *out = v;
  return true;
}

std::vector<uint8_t> encode_version(const std::string &text) {
  std::vector<uint8_t> out(40, 0);
  std::memcpy(out.data(), text.data(), text.size() < 40 ? text.size() : 40);
  return out;
}

uint16_t report_port(ReportKind k) {
  switch (k) {
    case ReportKind::kReal: return kReportRealPort;
    case ReportKind::kNormal: return kReportNormalPort;
    case ReportKind::kRich: return kReportRichPort;
  }
  return 0;
}

template <size_t N>
static void put_all(std::vector<uint8_t> &out, const std::array<float, N> &a) {
  for (float v : a) put_f32_le(out, v);
}
template <size_t N>
static void get_all(const uint8_t *p, std::array<float, N> *a) {
  for (size_t i = 0; i < N; ++i) (*a)[i] = get_f32_le(p + 4 * i);
}

std::vector<uint8_t> encode_report(const Report &r, ReportKind kind) {
  std::vector<uint8_t> out;
  out.reserve(kReportRichSize);
  put_u32_be(out, 0);  // size, patched below
  out.push_back(static_cast<uint8_t>((r.state & 0x0F) | (r.mode << 4)));
  put_u16_be(out, r.cmd_num);
  put_all(out, r.joints_rad);
  put_all(out, r.pose_mm_rad);
  put_all(out, r.torques_nm);  // -> 87
  if (kind != ReportKind::kReal) {
    out.push_back(r.brake_bits);
    out.push_back(r.enable_bits);
    out.push_back(r.error_code);
    out.push_back(r.warn_code);
    put_all(out, r.tcp_offset);
    put_all(out, r.payload);
    out.push_back(r.collision_sens);
    out.push_back(r.teach_sens);
    put_all(out, r.gravity);  // -> 145
  }
  if (kind == ReportKind::kRich) {
    out.push_back(r.device_type);
    out.push_back(r.axis_count);
    out.resize(kReportRichSize, 0);  // ids, version, motion limits, servo codes: zero
  }
  const uint32_t n = static_cast<uint32_t>(out.size());
  for (int i = 0; i < 4; ++i) out[static_cast<size_t>(i)] = static_cast<uint8_t>(n >> (24 - 8 * i));
  return out;
}

const char *report_error_name(ReportError e) {
  switch (e) {
    case ReportError::kNone: return "none";
    case ReportError::kSize: return "size";
    case ReportError::kState: return "state";
    case ReportError::kMode: return "mode";
    case ReportError::kSensitivity: return "sensitivity";
    case ReportError::kNonFinite: return "non-finite";
  }
  return "?";
}

bool report_size_valid(ReportKind kind, size_t size) {
  switch (kind) {
    case ReportKind::kReal: return size == kReportRealSize || size == kReportRealFtSize;
    case ReportKind::kNormal: return size == kReportNormalSize;
    case ReportKind::kRich: return size >= kReportRichSize && size <= 1024;
  }
  return false;
}

template <size_t N>
static bool finite_all(const std::array<float, N> &a) {
  for (float v : a)
    if (!std::isfinite(v)) return false;
  return true;
}

ReportError decode_report(const uint8_t *buf, size_t len, ReportKind kind, size_t expected_size, Report *out,
                          std::string *error) {
  auto fail = [&](ReportError e, const std::string &why) {
    if (error) *error = why;
    return e;
  };
  if (len < 4) return fail(ReportError::kSize, "report packet of " + std::to_string(len) + " bytes: no size field");
  const size_t size = get_u32_be(buf);
  if (size != len)
    return fail(ReportError::kSize,
                "report size field " + std::to_string(size) + " != packet length " + std::to_string(len));
  // A size this kind never has is refused even when the caller expects it:
  // the fields below are read up to that kind's size.
  if ((expected_size != 0 && size != expected_size) || !report_size_valid(kind, size))
    return fail(ReportError::kSize, "report size field " + std::to_string(size) + " is not a valid size for port " +
                                        std::to_string(report_port(kind)) +
                                        (expected_size ? " (this stream's is " + std::to_string(expected_size) + ")"
                                                       : std::string()));
  Report r;
  r.state = buf[4] & 0x0F;
  r.mode = buf[4] >> 4;
  if (r.state > kStateMax) return fail(ReportError::kState, "report state " + std::to_string(r.state) + " out of range 0..9");
  if (r.mode > kModeMax) return fail(ReportError::kMode, "report mode " + std::to_string(r.mode) + " out of range 0..11");
  r.cmd_num = get_u16_be(buf + 5);
  get_all(buf + 7, &r.joints_rad);
  get_all(buf + 35, &r.pose_mm_rad);
  get_all(buf + 59, &r.torques_nm);
  if (!finite_all(r.pose_mm_rad) || !finite_all(r.joints_rad))
    return fail(ReportError::kNonFinite, "report pose or joint angles not finite");
  if (!finite_all(r.torques_nm)) return fail(ReportError::kNonFinite, "report joint torques not finite");
  if (kind != ReportKind::kReal) {
    r.brake_bits = buf[87];
    r.enable_bits = buf[88];
    r.error_code = buf[89];
    r.warn_code = buf[90];
    get_all(buf + 91, &r.tcp_offset);
    get_all(buf + 115, &r.payload);
    r.collision_sens = buf[131];
    r.teach_sens = buf[132];
    get_all(buf + 133, &r.gravity);
    if (!finite_all(r.tcp_offset) || !finite_all(r.payload) || !finite_all(r.gravity))
      return fail(ReportError::kNonFinite, "report TCP offset, payload or gravity not finite");
    if (r.collision_sens > 5 || r.teach_sens > 5)
      return fail(ReportError::kSensitivity, "report sensitivities " + std::to_string(r.collision_sens) + "/" +
                                                 std::to_string(r.teach_sens) + " out of range 0..5");
  }
  if (kind == ReportKind::kRich) {
    r.device_type = buf[145];
    r.axis_count = buf[146];
  }
  *out = r;
  return ReportError::kNone;
}

void ReportFramer::push(const uint8_t *data, size_t len) {
  if (head_ > 0 && head_ == buf_.size()) {
    buf_.clear();
    head_ = 0;
  }
  buf_.insert(buf_.end(), data, data + len);
}

void ReportFramer::reset() {
  buf_.clear();
  head_ = 0;
  size_ = 0;
}

FrameStatus ReportFramer::next(Report *out, ReportError *why, std::string *error) {
  const size_t avail = buf_.size() - head_;
  if (avail < 4) return FrameStatus::kIncomplete;
  const uint8_t *p = buf_.data() + head_;
  const size_t size = get_u32_be(p);
  // The size field frames the stream: a size this port never sends (or, after
  // the first packet, a different one) means the stream is out of step.
  const bool ok = size_ ? size == size_ : report_size_valid(kind_, size);
  if (!ok) {
    *why = ReportError::kSize;
    if (error)
      *error = "report size field " + std::to_string(size) + " is not a valid size for port " +
               std::to_string(report_port(kind_)) +
               (size_ ? " (this stream's is " + std::to_string(size_) + ")" : std::string());
    return FrameStatus::kMalformed;
  }
  if (avail < size) return FrameStatus::kIncomplete;
  const ReportError e = decode_report(p, size, kind_, size_, out, error);
  head_ += size;
  if (head_ == buf_.size()) {
    buf_.clear();
    head_ = 0;
  } else if (head_ > 4096) {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(head_));
    head_ = 0;
  }
  if (e != ReportError::kNone) {
    *why = e;
    return FrameStatus::kMalformed;
  }
  if (!size_) size_ = size;
  return FrameStatus::kOk;
}

}  // namespace d6::lite6
