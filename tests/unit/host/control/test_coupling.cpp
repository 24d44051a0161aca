// Teleop coupling: the follower moves with the leader (translation, rotation);
// the haptic reference is the reaction of the follower's external wrench.
#include "control/coupling.hpp"
#include "test_util.hpp"

using namespace d6::control;

// X^L = X^L_0 ⊕ D  ⇒  ΔX^L = D  and  X^F_d = X^F_0 ⊕ D, for random poses.
static void follower_moves_with_leader(void **) {
  std::mt19937_64 g(61);
  const Vec6 range = vec6(0.5, 0.5, 0.5, 1.2, 0.7, 1.2);
  for (int k = 0; k < 500; ++k) {
    const Vec6 xl0 = t::rand6(g, range), xf0 = t::rand6(g, range);
    const Vec6 d = t::rand6(g, vec6(0.1, 0.1, 0.1, 0.5, 0.5, 0.5));
    const Vec6 xl = pose_compose(xl0, d);
    const Vec6 inc = leader_increment(xl0, xl);
    NEAR6(inc, d, 1e-9);
    const Vec6 xfd = follower_target(xf0, inc);
    // Same relative motion on both sides: T(X^F_0)⁻¹·T(X^F_d) = T(X^L_0)⁻¹·T(X^L).
    NEAR6(pose_between(xf0, xfd), pose_between(xl0, xl), 1e-9);
    // Identical initial poses: the follower target is the leader pose.
    NEAR6(follower_target(xl0, inc), xl, 1e-9);
  }
  NEAR6(leader_increment(range, range), Vec6::Zero(), 1e-12);
}

// Concrete directions: the leader moves +5 cm along its own (rotated) tool z
// and yaws +0.1 rad; the follower, whatever its orientation, does the same in
// its own tool frame — not the inverse (the paper's eq. 7 as printed).
static void directions_are_not_inverted(void **) {
  const Vec6 xl0 = vec6(0.3, 0.0, 0.4, 3.14159265358979, 0.0, 0.0);  // tool z pointing down
  const Vec6 xl = pose_compose(xl0, vec6(0, 0, 0.05, 0, 0, 0.1));
  NEAR(xl[2], 0.35, 1e-12);  // moved down in G
  const Vec6 inc = leader_increment(xl0, xl);
  NEAR6(inc, vec6(0, 0, 0.05, 0, 0, 0.1), 1e-12);
  const Vec6 xf0 = vec6(0.5, 0.2, 0.3, 3.14159265358979, 0.0, 1.5707963267949);
  const Vec6 xfd = follower_target(xf0, inc);
  NEAR(xfd[2], 0.25, 1e-12);  // the follower also moves down along its tool z
  NEAR(xfd[0], 0.5, 1e-12);
  NEAR(xfd[1], 0.2, 1e-12);
  const Eigen::Matrix3d rel = t::rot(xf0).transpose() * t::rot(xfd);
  NEAR(std::atan2(rel(1, 0), rel(0, 0)), 0.1, 1e-12);  // +0.1 rad about its own tool z
  // The paper's printed order would give the opposite motion:
  const Vec6 printed = pose_between(xl, xl0);
  NEAR(printed[2], -0.05, 1e-9);
  NEAR(printed[5], -0.1, 1e-12);
}

static void haptic_reference_is_reaction(void **) {
  const Vec6 w = vec6(0.5, -0.2, -3.0, 0.01, 0.02, -0.03);  // contact pushes back (−z)
  NEAR6(haptic_reference(w), -w, 0);
  NEAR(haptic_reference(w)[2], 3.0, 0);  // the operator must push +3 N to hold
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(follower_moves_with_leader),
      cmocka_unit_test(directions_are_not_inverted),
      cmocka_unit_test(haptic_reference_is_reaction),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
