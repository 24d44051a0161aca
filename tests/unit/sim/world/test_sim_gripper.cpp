// The gripper channel's two 1-DOF models (sim/world/gripper.hpp):
// - handle: settles where the fingers' spring balances the rendered force
//   (x = target + F/k), stays inside its range, refuses non-finite forces,
//   clamps the force to its limit;
// - parallel gripper: speed-limited travel, squeezes the object to exactly
//   the force limit (random targets/limits, fixed seed), no force without
//   contact, refuses out-of-range and non-finite commands (the last stays).
#include <cmath>

#include "d6_splitmix.h"
#include "world/gripper.hpp"
// CMocka last: its fail() macro clashes with the standard library headers.
#include "cmocka.hpp"

using namespace d6sim;

static void settle_handle(HandleModel &h, double s) {
  for (int i = 0; i < static_cast<int>(s * 1000); ++i) h.step(1e-3);
}

static void test_handle_balance(void **) {
  HandleParams p;
  HandleModel h(p);
  assert_true(std::fabs(h.position_m() - p.finger_target_m) < 1e-12);
  uint64_t s = 7;
  for (int k = 0; k < 20; ++k) {
    const double f = 6.0 * d6_splitmix_unit(&s) - 3.0;  // −3..3 N
    assert_true(h.command_force(f));
    settle_handle(h, 2.0);
    const double want = std::fmin(std::fmax(p.finger_target_m + f / p.finger_k_npm, p.range_min_m), p.range_max_m);
    assert_true(std::fabs(h.position_m() - want) < 1e-5);
    assert_true(std::fabs(h.force_n() - f) < 1e-12);
  }
  // Clamped to the range and to the force limit; non-finite refused.
  assert_true(h.command_force(1e6));
  assert_true(h.force_n() == p.max_force_n);
  settle_handle(h, 2.0);
  assert_true(h.position_m() <= p.range_max_m && h.position_m() >= p.range_min_m);
  assert_false(h.command_force(NAN));
  assert_true(h.force_n() == p.max_force_n);
}

static void test_gripper_squeeze(void **) {
  GripperParams p;
  uint64_t s = 11;
  for (int k = 0; k < 30; ++k) {
    ParallelGripper g(p);
    const double limit = 1.0 + 15.0 * d6_splitmix_unit(&s);
    const double target = p.object_width_m * d6_splitmix_unit(&s) * 0.5;  // inside the object
    assert_true(g.command_position(target, limit));
    double prev = g.position_m();
    for (int i = 0; i < 2000; ++i) {
      g.step(1e-3);
      assert_true(prev - g.position_m() <= p.speed_mps * 1e-3 + 1e-12);  // speed limit
      prev = g.position_m();
    }
    const double x_min = p.object_width_m - limit / p.object_stiffness_npm;
    const double want_x = std::fmax(target, x_min);
    assert_true(std::fabs(g.position_m() - want_x) < 1e-12);
    assert_true(std::fabs(g.force_n() - p.object_stiffness_npm * (p.object_width_m - want_x)) < 1e-9);
    assert_true(g.force_n() <= limit + 1e-9);
  }
}

static void test_gripper_free_and_refusals(void **) {
  GripperParams p;
  ParallelGripper g(p);
  assert_true(g.command_position(p.object_width_m + 0.01, 0.0));  // stops before the object
  for (int i = 0; i < 2000; ++i) g.step(1e-3);
  assert_true(std::fabs(g.position_m() - (p.object_width_m + 0.01)) < 1e-12);
  assert_true(g.force_n() == 0.0);
  assert_false(g.command_position(-0.01, 5));
  assert_false(g.command_position(p.range_max_m + 0.01, 5));
  assert_false(g.command_position(NAN, 5));
  assert_false(g.command_position(0.02, -1));
  assert_false(g.command_position(0.02, INFINITY));
  for (int i = 0; i < 100; ++i) g.step(1e-3);
  assert_true(std::fabs(g.position_m() - (p.object_width_m + 0.01)) < 1e-12);  // the last command stays
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_handle_balance),
      cmocka_unit_test(test_gripper_squeeze),
      cmocka_unit_test(test_gripper_free_and_refusals),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
