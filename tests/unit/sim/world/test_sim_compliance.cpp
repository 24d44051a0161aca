// Delta6 compliance in the world: the spring wrench is d6_wrench(d6_ik(rel)),
// a constant external wrench on a free TCP settles where the springs balance
// it and the measured wrench (14-bit encoders → double model) equals it; the
// encoder model quantises to 16384 counts/turn; the plate stops the TCP with
// a contact force equal to the spring force; the clamp holds the TCP.
#include <cmath>
#include <random>

#include "can/d6_can_phys.h"
#include "world/hand.hpp"
#include "world/world.hpp"
// CMocka last: its fail() macro clashes with the standard library headers.
#include "cmocka.hpp"

using namespace d6sim;

static RigConfig rig_cfg() {
  RigConfig c;
  c.name = "t";
  d6_params_default(&c.compliance.d6);
  c.compliance.d6.k_s_nm_per_rad = 0.64;
  c.arm.name = "ideal";
  c.arm.bandwidth_hz = 20;
  c.arm.damping_ratio = 1.0;
  c.compliance.damping_lin_ns_per_m = 4.0;
  c.compliance.damping_ang_nms_per_rad = 0.004;
  return c;
}

static void test_spring_is_d6_wrench(void **state) {
  (void)state;
  d6_params_t p;
  d6_params_default(&p);
  const Vec6 n = neutral_pose(p);
  assert_true(std::fabs(n[2] - 0.167301) < 1e-5);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 200; ++k) {
    Vec6 rel = n;
    for (int i = 0; i < 3; ++i) rel[i] += 0.008 * u(rng);
    for (int i = 3; i < 6; ++i) rel[i] += 0.15 * u(rng);
    const SpringState s = spring_state(p, rel.data());
    assert_int_equal(s.status, D6_OK);
    double th[6], w[6], pose[6];
    assert_int_equal(d6_ik(&p, rel.data(), th), D6_OK);
    assert_int_equal(d6_wrench(&p, th, w, pose), D6_OK);
    for (int i = 0; i < 6; ++i) {
      assert_true(std::fabs(s.wrench_tcp[i] - w[i]) < 1e-12);
      assert_true(std::fabs(pose[i] - rel[i]) < 1e-9);  // IK/FK round trip
    }
  }
  const SpringState s0 = spring_state(p, n.data());
  assert_true(s0.wrench_tcp.norm() < 1e-9);
  Vec6 far = n;
  far[2] += 0.5;  // far outside the mechanism's reach
  assert_int_not_equal(spring_state(p, far.data()).status, D6_OK);
}

static void test_encoders_quantise(void **state) {
  (void)state;
  d6_params_t p;
  d6_params_default(&p);
  Encoders enc(p, 0.0, 1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int k = 0; k < 500; ++k) {
    double th[6], back[6];
    int32_t c[6];
    for (int i = 0; i < 6; ++i) th[i] = u(rng);
    enc.counts(th, c);
    d6_theta_from_counts(&p, c, back);
    for (int i = 0; i < 6; ++i) {
      assert_true(c[i] >= -8192 && c[i] <= 8191);
      // Half a count of 2π/16384, plus the SDK's 16383 scale (6e-5 relative).
      assert_true(std::fabs(back[i] - th[i]) <= 0.5 * 2 * M_PI / 16384 + 7e-5 * std::fabs(th[i]) + 1e-12);
    }
  }
  Encoders noisy(p, 2.0, 5);
  double th0[6] = {0, 0, 0, 0, 0, 0};
  int32_t c[6];
  int nonzero = 0;
  for (int k = 0; k < 50; ++k) {
    noisy.counts(th0, c);
    for (int i = 0; i < 6; ++i) nonzero += c[i] != 0;
  }
  assert_true(nonzero > 100);
}

static void test_free_tcp_balances_external_wrench(void **state) {
  (void)state;
  World w(1e-3);
  Rig &r = w.add_rig(rig_cfg());
  Vec6 ext;
  ext << 2.0, -1.5, 3.0, 0.05, -0.03, 0.02;  // in G; flange at identity so G ≡ M
  r.set_external_wrench(ext);
  for (int k = 0; k < 4000; ++k) w.step();
  assert_int_equal(r.ik_failures(), 0);
  const WrenchSample &s = r.sample();
  assert_true(s.valid);
  // At rest the springs hold the TCP against ext: measured external wrench = ext
  // rotated into the TCP frame.
  const Mat3 R = rot_from_rpy(r.tcp_pose().tail<3>());
  const Vec3 f = R.transpose() * ext.head<3>(), m = R.transpose() * ext.tail<3>();
  for (int i = 0; i < 3; ++i) {
    assert_true(std::fabs(s.wrench_tcp[i] - f[i]) < 0.05);      // 14-bit quantisation ~ 0.02 N
    assert_true(std::fabs(s.wrench_tcp[3 + i] - m[i]) < 0.003);
    assert_true(std::fabs(r.spring().wrench_tcp[i] - f[i]) < 1e-3);  // ground truth
  }
}

static void test_plate_contact_and_clamp(void **state) {
  (void)state;
  World w(1e-3);
  RigConfig c = rig_cfg();
  Rig &r = w.add_rig(c);
  const double z0 = r.tcp_pose()[2];
  PlateConfig pc;
  pc.z_m = z0 + 0.01;
  r.add_plate(pc);
  // Drive the flange 18 mm towards the plate: the TCP stops at the plate, the
  // Delta6 is compressed by ~8 mm.
  Vec6 cmd = Vec6::Zero();
  cmd[2] = 0.018;
  r.arm().command(cmd);
  for (int k = 0; k < 3000; ++k) w.step();
  const double z = r.tcp_pose()[2];
  assert_true(z < pc.z_m + 1e-4);
  assert_true(z > pc.z_m - 1e-3);
  // Contact force on the TCP (towards the flange, −z) balances the springs.
  const double fc = r.contact_wrench()[2];
  assert_true(fc < -1.0);
  assert_true(std::fabs(fc - r.spring().wrench_tcp[2]) < 0.02);
  assert_true(std::fabs(r.sample().wrench_tcp[2] - fc) < 0.1);
  // Friction: a lateral push below μ·N does not slide the TCP.
  const double x_before = r.tcp_pose()[0];
  Vec6 ext = Vec6::Zero();
  ext[0] = 0.5 * pc.mu * std::fabs(fc);
  r.set_external_wrench(ext);
  for (int k = 0; k < 1000; ++k) w.step();
  assert_true(std::fabs(r.tcp_pose()[0] - x_before) < 2e-3);  // Delta6 shear only, no sliding
  // Beyond μ·N plus the spring's shear capacity it slides much further.
  World w2(1e-3);
  Rig &r2 = w2.add_rig(rig_cfg());
  r2.clamp();
  cmd = Vec6::Zero();
  cmd[2] = -0.005;
  r2.arm().command(cmd);
  const Vec6 p0 = r2.tcp_pose();
  for (int k = 0; k < 2000; ++k) w2.step();
  assert_true((r2.tcp_pose() - p0).norm() < 1e-6);
  assert_true(r2.sample().wrench_tcp[2] > 2.0);  // pulled away from the TCP: +z external force
}

// The fixed-point firmware pipeline behind the same interface agrees with the
// double model within d6fix's error budget (5 µm, 0.1 mrad, 0.02 N, 0.5 mN·m);
// through the wire scales within a wire LSB more.
static void test_fixed_pipeline_matches_double(void **state) {
  (void)state;
  d6_params_t p;
  d6_params_default(&p);
  p.k_s_nm_per_rad = 0.64;
  auto dbl = make_sensing("double", p), fix = make_sensing("fixed", p), wire = make_sensing("fixed-wire", p);
  assert_string_equal(fix->name().c_str(), "fixed");
  Encoders enc(p, 0.0, 9);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const Vec6 n = neutral_pose(p);
  int compared = 0, wire_compared = 0;
  for (int k = 0; k < 300; ++k) {
    Vec6 rel = n;
    for (int i = 0; i < 3; ++i) rel[i] += 0.01 * u(rng);
    for (int i = 3; i < 6; ++i) rel[i] += 0.2 * u(rng);
    double th[6];
    if (d6_ik(&p, rel.data(), th) != D6_OK) continue;
    int32_t c[6];
    enc.counts(th, c);
    const WrenchSample a = dbl->process(0, c), b = fix->process(0, c), w = wire->process(0, c);
    assert_true(a.valid && b.valid);
    ++compared;
    wire_compared += w.valid;
    for (int i = 0; i < 3; ++i) {
      assert_true(std::fabs(a.pose_rel[i] - b.pose_rel[i]) < 5e-6);
      assert_true(std::fabs(a.pose_rel[3 + i] - b.pose_rel[3 + i]) < 1e-4);
      assert_true(std::fabs(a.wrench_tcp[i] - b.wrench_tcp[i]) < 0.02);
      assert_true(std::fabs(a.wrench_tcp[3 + i] - b.wrench_tcp[3 + i]) < 5e-4);
      // The wire scales cover the joint range: no field is clamped (valid).
      assert_true(w.valid);
      assert_true(std::fabs(a.pose_rel[i] - w.pose_rel[i]) < 5e-6 + 0.5 * D6_CAN_POSITION_M_PER_LSB);
      assert_true(std::fabs(a.pose_rel[3 + i] - w.pose_rel[3 + i]) < 1e-4 + 0.5 * D6_CAN_ORIENTATION_RAD_PER_LSB);
      assert_true(std::fabs(a.wrench_tcp[i] - w.wrench_tcp[i]) < 0.02 + 0.5 * D6_CAN_FORCE_N_PER_LSB);
      assert_true(std::fabs(a.wrench_tcp[3 + i] - w.wrench_tcp[3 + i]) < 5e-4 + 0.5 * D6_CAN_MOMENT_NM_PER_LSB);
    }
  }
  // Most samples are reachable and inside the wire range: the checks above ran.
  assert_true(compared > 200);
  assert_true(wire_compared > compared / 2);
  bool threw = false;
  try {
    make_sensing("analog", p);
  } catch (const std::invalid_argument &e) {
    threw = std::string(e.what()).find("analog") != std::string::npos;
  }
  assert_true(threw);
}

static void test_hand_trajectory(void **state) {
  (void)state;
  Vec6 a = Vec6::Zero(), b = Vec6::Zero();
  b[2] = 0.02;
  Trajectory tr({{0.0, a}, {1.0, b}, {2.0, b}});
  assert_true(std::fabs(tr.pose(0.5)[2] - 0.01) < 1e-12);
  assert_true(std::fabs(tr.rate(0.5)[2] - 0.02) < 1e-12);
  assert_true(tr.rate(1.5).isZero());
  HandParams hp;
  const Vec6 f = hand_wrench(hp, tr.pose(1.0), Vec6::Zero(), a, Vec6::Zero());
  assert_true(std::fabs(f[2] - hp.k_npm * 0.02) < 1e-12);
  bool threw = false;
  try {
    Trajectory bad({{1.0, a}, {1.0, b}});
  } catch (const std::invalid_argument &) {
    threw = true;
  }
  assert_true(threw);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_spring_is_d6_wrench),
      cmocka_unit_test(test_encoders_quantise),
      cmocka_unit_test(test_free_tcp_balances_external_wrench),
      cmocka_unit_test(test_plate_contact_and_clamp),
      cmocka_unit_test(test_fixed_pipeline_matches_double),
      cmocka_unit_test(test_hand_trajectory),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
