// The Lite6 protocol codec: command frames and report packets round-trip over
// random samples (fixed seed), streams split anywhere reassemble, and malformed
// input (length fields, size fields, state/mode ranges, non-finite values,
// truncation, bad version strings) is rejected with a reason. The pose
// conventions at the boundary (frames.hpp) agree as rotation matrices.
#include "d6_splitmix.h"
#include "lite6/frames.hpp"
#include "lite6/protocol.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "cmocka.hpp"  // last: its fail() macro clashes with <ios>

namespace l6 = d6::lite6;

static uint8_t rnd8(uint64_t *s) { return static_cast<uint8_t>(d6_splitmix64(s)); }
static float rndf(uint64_t *s, double lo, double hi) {
  return static_cast<float>(lo + (hi - lo) * d6_splitmix_unit(s));
}

static void test_request_round_trip(void **) {
  uint64_t seed = 0x11e6;
  for (int n = 0; n < 2000; ++n) {
    l6::Request q;
    q.tid = static_cast<uint16_t>(d6_splitmix64(&seed));
    q.protocol = static_cast<uint16_t>(d6_splitmix64(&seed) % 4);
    q.reg = rnd8(&seed);
    q.params.resize(d6_splitmix64(&seed) % 64);
    for (auto &b : q.params) b = rnd8(&seed);
    const std::vector<uint8_t> w = l6::encode_request(q);
    assert_int_equal(w.size(), l6::kRequestHeader + q.params.size());
    assert_int_equal(l6::get_u16_be(w.data() + 4), 1 + q.params.size());
    // Every proper prefix is incomplete; the whole frame decodes to q.
    for (size_t k = 0; k < w.size(); ++k) {
      l6::Request r;
      size_t used = 0;
      assert_int_equal(static_cast<int>(l6::decode_request(w.data(), k, &r, &used, nullptr)),
                       static_cast<int>(l6::FrameStatus::kIncomplete));
    }
    std::vector<uint8_t> two = w;
    two.insert(two.end(), w.begin(), w.end());
    l6::Request r;
    size_t used = 0;
    assert_int_equal(static_cast<int>(l6::decode_request(two.data(), two.size(), &r, &used, nullptr)),
                     static_cast<int>(l6::FrameStatus::kOk));
    assert_int_equal(used, w.size());
    assert_int_equal(r.tid, q.tid);
    assert_int_equal(r.protocol, q.protocol);
    assert_int_equal(r.reg, q.reg);
    assert_true(r.params == q.params);
  }
}

static void test_response_round_trip_and_malformed(void **) {
  uint64_t seed = 0x2e57;
  for (int n = 0; n < 2000; ++n) {
    l6::Response q;
    q.tid = static_cast<uint16_t>(d6_splitmix64(&seed));
    q.protocol = 2;
    q.reg = rnd8(&seed);
    q.status = rnd8(&seed);
    q.data.resize(d6_splitmix64(&seed) % 48);
    for (auto &b : q.data) b = rnd8(&seed);
    const std::vector<uint8_t> w = l6::encode_response(q);
    l6::Response r;
    size_t used = 0;
    assert_int_equal(static_cast<int>(l6::decode_response(w.data(), w.size(), &r, &used, nullptr)),
                     static_cast<int>(l6::FrameStatus::kOk));
    assert_int_equal(used, w.size());
    assert_int_equal(r.tid, q.tid);
    assert_int_equal(r.status, q.status);
    assert_true(r.data == q.data);
  }
  // A response's length field covers register + status: 0 and 1 are malformed.
  for (uint8_t len : {uint8_t{0}, uint8_t{1}}) {
    const uint8_t w[8] = {0, 1, 0, 2, 0, len, 13, 0};
    l6::Response r;
    size_t used = 0;
    std::string err;
    assert_int_equal(static_cast<int>(l6::decode_response(w, sizeof w, &r, &used, &err)),
                     static_cast<int>(l6::FrameStatus::kMalformed));
    assert_false(err.empty());
  }
  const uint8_t req0[7] = {0, 1, 0, 2, 0, 0, 1};
  l6::Request q;
  size_t used = 0;
  assert_int_equal(static_cast<int>(l6::decode_request(req0, sizeof req0, &q, &used, nullptr)),
                   static_cast<int>(l6::FrameStatus::kMalformed));
}

static void test_tid_and_params(void **) {
  assert_int_equal(l6::next_tid(1), 2);
  assert_int_equal(l6::next_tid(65534), 65535);
  assert_int_equal(l6::next_tid(65535), 1);
  // servo Cartesian: 9 little-endian f32
  const auto p = l6::params_servo_cartesian({1.0f, -2.0f, 3.5f, 3.14159274f, 0.0f, -0.5f}, 100.0f, 2000.0f, 0.0f);
  assert_int_equal(p.size(), 36);
  const uint8_t one[4] = {0x00, 0x00, 0x80, 0x3f};
  assert_memory_equal(p.data(), one, 4);
  const uint8_t hundred[4] = {0x00, 0x00, 0xc8, 0x42};
  assert_memory_equal(p.data() + 24, hundred, 4);
  assert_true(l6::get_f32_le(p.data() + 4) == -2.0f);
  // tool GPIO write: host id 9, u16 BE address, f32 LE value, sync byte
  const auto g = l6::params_tool_gpio_write16(l6::kToolGpioDigitalOut, 257.0f, true, 1);
  const uint8_t gw[8] = {9, 0x0a, 0x15, 0x00, 0x80, 0x80, 0x43, 1};
  assert_int_equal(g.size(), 8);
  assert_memory_equal(g.data(), gw, 8);
  assert_int_equal(l6::params_tool_gpio_write16(l6::kToolGpioDigitalOut, 0.0f, false, 0).size(), 7);
  assert_int_equal(l6::tool_digital_word(0, true), 0x0101);
  assert_int_equal(l6::tool_digital_word(0, false), 0x0100);
  assert_int_equal(l6::tool_digital_word(1, true), 0x0202);
  assert_int_equal(l6::tool_digital_word(1, false), 0x0200);
}

static l6::Report random_report(uint64_t *s) {
  l6::Report r;
  r.state = static_cast<uint8_t>(d6_splitmix64(s) % 10);
  r.mode = static_cast<uint8_t>(d6_splitmix64(s) % 12);
  r.cmd_num = static_cast<uint16_t>(d6_splitmix64(s));
  for (auto &v : r.joints_rad) v = rndf(s, -3, 3);
  for (auto &v : r.pose_mm_rad) v = rndf(s, -700, 700);
  for (auto &v : r.torques_nm) v = rndf(s, -50, 50);
  r.brake_bits = rnd8(s);
  r.enable_bits = rnd8(s);
  r.error_code = rnd8(s);
  r.warn_code = rnd8(s);
  for (auto &v : r.tcp_offset) v = rndf(s, -100, 100);
  for (auto &v : r.payload) v = rndf(s, 0, 1);
  r.collision_sens = static_cast<uint8_t>(d6_splitmix64(s) % 6);
  r.teach_sens = static_cast<uint8_t>(d6_splitmix64(s) % 6);
  for (auto &v : r.gravity) v = rndf(s, -1, 1);
  r.device_type = 9;
  r.axis_count = 6;
  return r;
}

static void assert_report_equal(const l6::Report &a, const l6::Report &b, l6::ReportKind k) {
  assert_int_equal(a.state, b.state);
  assert_int_equal(a.mode, b.mode);
  assert_int_equal(a.cmd_num, b.cmd_num);
  assert_true(a.joints_rad == b.joints_rad);
  assert_true(a.pose_mm_rad == b.pose_mm_rad);
  assert_true(a.torques_nm == b.torques_nm);
  if (k == l6::ReportKind::kReal) return;
  assert_int_equal(a.enable_bits, b.enable_bits);
  assert_int_equal(a.error_code, b.error_code);
  assert_int_equal(a.warn_code, b.warn_code);
  assert_true(a.tcp_offset == b.tcp_offset);
  assert_true(a.payload == b.payload);
  assert_int_equal(a.collision_sens, b.collision_sens);
  assert_true(a.gravity == b.gravity);
  if (k == l6::ReportKind::kRich) assert_int_equal(a.device_type, b.device_type);
}

static const l6::ReportKind kKinds[] = {l6::ReportKind::kReal, l6::ReportKind::kNormal, l6::ReportKind::kRich};

static void test_report_round_trip_and_framing(void **) {
  uint64_t seed = 0x4e90;
  for (l6::ReportKind k : kKinds) {
    const size_t want = k == l6::ReportKind::kReal ? 87 : k == l6::ReportKind::kNormal ? 145 : 245;
    std::vector<l6::Report> sent;
    std::vector<uint8_t> stream;
    for (int n = 0; n < 300; ++n) {
      sent.push_back(random_report(&seed));
      const auto w = l6::encode_report(sent.back(), k);
      assert_int_equal(w.size(), want);
      assert_int_equal(l6::get_u32_be(w.data()), want);
      l6::Report r;
      std::string err;
      assert_int_equal(static_cast<int>(l6::decode_report(w.data(), w.size(), k, 0, &r, &err)),
                       static_cast<int>(l6::ReportError::kNone));
      assert_report_equal(r, sent.back(), k);
      stream.insert(stream.end(), w.begin(), w.end());
    }
    // The stream in random chunks (1..300 bytes) reassembles packet by packet.
    l6::ReportFramer f(k);
    size_t off = 0, got = 0;
    while (off < stream.size()) {
      const size_t c = std::min<size_t>(stream.size() - off, 1 + d6_splitmix64(&seed) % 300);
      f.push(stream.data() + off, c);
      off += c;
      l6::Report r;
      l6::ReportError why;
      l6::FrameStatus s;
      while ((s = f.next(&r, &why, nullptr)) == l6::FrameStatus::kOk) assert_report_equal(r, sent[got++], k);
      assert_int_equal(static_cast<int>(s), static_cast<int>(l6::FrameStatus::kIncomplete));
    }
    assert_int_equal(got, sent.size());
    assert_int_equal(f.pending(), 0);
    assert_int_equal(f.packet_size(), want);
  }
}

static l6::ReportError decode_one(const std::vector<uint8_t> &w, l6::ReportKind k, std::string *err) {
  l6::Report r;
  return l6::decode_report(w.data(), w.size(), k, 0, &r, err);
}

static void test_report_malformed(void **) {
  uint64_t seed = 0xbad;
  for (l6::ReportKind k : kKinds) {
    for (int n = 0; n < 200; ++n) {
      const l6::Report good = random_report(&seed);
      const auto w = l6::encode_report(good, k);
      std::string err;
      // size field off by one either way, zero, huge
      for (uint32_t size : {uint32_t(w.size() + 1), uint32_t(w.size() - 1), 0u, 0xFFFFFFFFu}) {
        auto b = w;
        for (int i = 0; i < 4; ++i) b[static_cast<size_t>(i)] = static_cast<uint8_t>(size >> (24 - 8 * i));
        err.clear();
        assert_int_equal(static_cast<int>(decode_one(b, k, &err)), static_cast<int>(l6::ReportError::kSize));
        assert_non_null(strstr(err.c_str(), "size field"));
        // The framer refuses to frame by it (no waiting for 4 GB).
        l6::ReportFramer f(k);
        f.push(b.data(), b.size());
        l6::Report r;
        l6::ReportError why = l6::ReportError::kNone;
        const l6::FrameStatus s = f.next(&r, &why, &err);
        if (size == w.size() + 1 && k == l6::ReportKind::kRich) {
          // 246 is a size the rich port may send: the framer waits for the byte
          // it announces, and decode_report above caught the mismatch.
          assert_int_equal(static_cast<int>(s), static_cast<int>(l6::FrameStatus::kIncomplete));
          continue;
        }
        assert_int_equal(static_cast<int>(s), static_cast<int>(l6::FrameStatus::kMalformed));
        assert_int_equal(static_cast<int>(why), static_cast<int>(l6::ReportError::kSize));
      }
      // state 10..15, mode 12..15
      auto b = w;
      b[4] = static_cast<uint8_t>((good.mode << 4) | (10 + d6_splitmix64(&seed) % 6));
      assert_int_equal(static_cast<int>(decode_one(b, k, &err)), static_cast<int>(l6::ReportError::kState));
      b = w;
      b[4] = static_cast<uint8_t>(((12 + d6_splitmix64(&seed) % 4) << 4) | good.state);
      assert_int_equal(static_cast<int>(decode_one(b, k, &err)), static_cast<int>(l6::ReportError::kMode));
      assert_non_null(strstr(err.c_str(), "mode"));
      // non-finite pose component
      l6::Report nan = good;
      nan.pose_mm_rad[d6_splitmix64(&seed) % 6] =
          n % 2 ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity();
      assert_int_equal(static_cast<int>(decode_one(l6::encode_report(nan, k), k, &err)),
                       static_cast<int>(l6::ReportError::kNonFinite));
      // ... and in every other float field the report carries
      {
        const float bad = n % 2 ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::quiet_NaN();
        l6::Report t = good;
        t.torques_nm[d6_splitmix64(&seed) % t.torques_nm.size()] = bad;
        assert_int_equal(static_cast<int>(decode_one(l6::encode_report(t, k), k, &err)),
                         static_cast<int>(l6::ReportError::kNonFinite));
        if (k != l6::ReportKind::kReal) {
          for (int field = 0; field < 3; ++field) {
            l6::Report e = good;
            if (field == 0) e.tcp_offset[d6_splitmix64(&seed) % e.tcp_offset.size()] = bad;
            if (field == 1) e.payload[d6_splitmix64(&seed) % e.payload.size()] = bad;
            if (field == 2) e.gravity[d6_splitmix64(&seed) % e.gravity.size()] = bad;
            assert_int_equal(static_cast<int>(decode_one(l6::encode_report(e, k), k, &err)),
                             static_cast<int>(l6::ReportError::kNonFinite));
          }
        }
      }
      if (k != l6::ReportKind::kReal) {
        l6::Report sens = good;
        sens.teach_sens = 6;
        assert_int_equal(static_cast<int>(decode_one(l6::encode_report(sens, k), k, &err)),
                         static_cast<int>(l6::ReportError::kSensitivity));
      }
      // truncation: a prefix is incomplete, and pending() says bytes were left
      l6::ReportFramer f(k);
      const size_t cut = 4 + d6_splitmix64(&seed) % (w.size() - 4);
      f.push(w.data(), cut);
      l6::Report r;
      l6::ReportError why;
      assert_int_equal(static_cast<int>(f.next(&r, &why, nullptr)), static_cast<int>(l6::FrameStatus::kIncomplete));
      assert_int_equal(f.pending(), cut);
    }
  }
  // The real port's packet size is fixed per connection: 87 then 135 is out of step.
  l6::Report r0;
  auto a = l6::encode_report(r0, l6::ReportKind::kReal);
  auto b = a;
  b.resize(135, 0);
  b[3] = 135;
  l6::ReportFramer f(l6::ReportKind::kReal);
  f.push(a.data(), a.size());
  f.push(b.data(), b.size());
  l6::Report r;
  l6::ReportError why;
  std::string err;
  assert_int_equal(static_cast<int>(f.next(&r, &why, &err)), static_cast<int>(l6::FrameStatus::kOk));
  assert_int_equal(static_cast<int>(f.next(&r, &why, &err)), static_cast<int>(l6::FrameStatus::kMalformed));
  assert_non_null(strstr(err.c_str(), "this stream's is 87"));
  // ... while a stream of 135-byte packets (F/T) is valid from the start.
  l6::ReportFramer g(l6::ReportKind::kReal);
  g.push(b.data(), b.size());
  assert_int_equal(static_cast<int>(g.next(&r, &why, &err)), static_cast<int>(l6::FrameStatus::kOk));
}

static void test_version(void **) {
  l6::Version v;
  std::string err;
  const auto w = l6::encode_version("6,9,LI1006EMU0001,AC1300EMU0001,v2.5.0");
  assert_int_equal(w.size(), 40);
  assert_true(l6::parse_version(w.data(), w.size(), &v, &err));
  assert_int_equal(v.axis, 6);
  assert_int_equal(v.type, 9);
  assert_string_equal(v.arm_sn.c_str(), "LI1006EMU0001");
  assert_int_equal(v.major, 2);
  assert_int_equal(v.minor, 5);
  assert_int_equal(v.patch, 0);
  assert_true(v.ge(1, 8, 6));
  assert_true(v.ge(2, 5, 0));
  assert_false(v.ge(2, 5, 1));
  assert_false(v.ge(3, 0, 0));
  for (const char *bad : {"", "6,9,SN,BOX", "x,9,SN,BOX,v2.5.0", "6,9,SN,BOX,2.5.0", "6,9,SN,BOX,v2.5",
                          "6,,SN,BOX,v1.2.3", "6,9,SN,BOX,v-1.2.3"}) {
    const auto b = l6::encode_version(bad);
    err.clear();
    assert_false(l6::parse_version(b.data(), b.size(), &v, &err));
    assert_non_null(strstr(err.c_str(), "expected axis,type"));
  }
  assert_non_null(strstr(l6::error_text(60).c_str(), "servo"));
  assert_non_null(strstr(l6::error_text(77).c_str(), "77"));
}

/// Frames: the controller's fixed-axis roll/pitch/yaw (R = Rz·Ry·Rx, mm) and the
/// project's intrinsic XYZ (R = Rx·Ry·Rz, m) describe the same rotation matrix.
static void test_frames(void **) {
  using Eigen::AngleAxisd;
  using Eigen::Matrix3d;
  using Eigen::Vector3d;
  uint64_t seed = 0xf4a3;
  double worst = 0.0;
  for (int n = 0; n < 5000; ++n) {
    std::array<double, 6> l{};
    for (int i = 0; i < 3; ++i) l[static_cast<size_t>(i)] = -500 + 1000 * d6_splitmix_unit(&seed);
    l[3] = -M_PI + 2 * M_PI * d6_splitmix_unit(&seed);
    l[4] = -1.5 + 3.0 * d6_splitmix_unit(&seed);  // away from the gimbal lock at ±π/2
    l[5] = -M_PI + 2 * M_PI * d6_splitmix_unit(&seed);
    const auto p = l6::project_pose(l);
    const Matrix3d Rl = (AngleAxisd(l[5], Vector3d::UnitZ()) * AngleAxisd(l[4], Vector3d::UnitY()) *
                         AngleAxisd(l[3], Vector3d::UnitX())).toRotationMatrix();
    const Matrix3d Rp = (AngleAxisd(p[3], Vector3d::UnitX()) * AngleAxisd(p[4], Vector3d::UnitY()) *
                         AngleAxisd(p[5], Vector3d::UnitZ())).toRotationMatrix();
    worst = std::max(worst, (Rl - Rp).cwiseAbs().maxCoeff());
    for (int i = 0; i < 3; ++i) assert_true(std::fabs(p[static_cast<size_t>(i)] - l[static_cast<size_t>(i)] * 1e-3) < 1e-12);
    const auto back = l6::lite6_pose(p);
    for (size_t i = 0; i < 3; ++i) assert_true(std::fabs(back[i] - l[i]) < 1e-9);
    for (size_t i = 3; i < 6; ++i) assert_true(std::fabs(std::remainder(back[i] - l[i], 2 * M_PI)) < 1e-9);
  }
  assert_true(worst < 1e-12);
  // A rotation about one axis reads the same in both conventions.
  for (size_t axis = 3; axis < 6; ++axis) {
    std::array<double, 6> l{};
    l[axis] = 0.7;
    const auto p = l6::project_pose(l);
    for (size_t i = 3; i < 6; ++i) assert_true(std::fabs(p[i] - l[i]) < 1e-12);
  }
  // The gimbal lock maps back to the same matrix.
  const std::array<double, 6> g{0, 0, 0, 0.3, M_PI / 2, -0.4};
  const auto gb = l6::project_pose(l6::lite6_pose(l6::project_pose(g)));
  const auto gp = l6::project_pose(g);
  const Matrix3d A = (AngleAxisd(gp[3], Vector3d::UnitX()) * AngleAxisd(gp[4], Vector3d::UnitY()) *
                      AngleAxisd(gp[5], Vector3d::UnitZ())).toRotationMatrix();
  const Matrix3d B = (AngleAxisd(gb[3], Vector3d::UnitX()) * AngleAxisd(gb[4], Vector3d::UnitY()) *
                      AngleAxisd(gb[5], Vector3d::UnitZ())).toRotationMatrix();
  assert_true((A - B).cwiseAbs().maxCoeff() < 1e-9);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_request_round_trip),
      cmocka_unit_test(test_response_round_trip_and_malformed),
      cmocka_unit_test(test_tid_and_params),
      cmocka_unit_test(test_report_round_trip_and_framing),
      cmocka_unit_test(test_report_malformed),
      cmocka_unit_test(test_version),
      cmocka_unit_test(test_frames),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
