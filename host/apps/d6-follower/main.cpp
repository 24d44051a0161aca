// d6-follower: the follower side's application node. The impedance loop
// (host/nodes FollowerNode) at f_impd on the latest DELTA6_SAMPLE / ARM_STATE /
// GRIPPER_STATE of its host bus, publishing ARM_COMMAND and GRIPPER_COMMAND
// (position reference δ̂); TELEOP_SETPOINT in (validated, held, watchdog),
// TELEOP_FEEDBACK out at f_tele through the network model.
#include "apps/common/node_main.hpp"
#include "nodes/follower.hpp"

using namespace d6;

constexpr const char *kFollowerDefaultsYaml = R"(
follower:
  K: [300, 300, 500, 2.4, 2.4, 1.2]     # K^F, N/m and N*m/rad (Table II)
  B: [2, 2, 3, 0.2, 0.2, 0.1]           # B^F, N*s/m and N*m*s/rad (Table II)
  tau_v_s: 0.03                         # velocity low-pass (Table II)
  damping_on: velocity                  # velocity (eq. 5) | velocity_error
  kp: [0.1, 0.1, 0.25, 20, 20, 40]      # k_p per step, mm/N and mrad/(N*m) (Table II)
  ki: [0.01, 0.01, 0.02, 5, 5, 10]      # k_i, mm/(N*s) and mrad/(N*m*s) (Table II)
  kd: [0, 0, 0, 0, 0, 0]                # k_d (not in Table II)
  contact_wrench: [0.5, 0.5, 0.5, 0.02, 0.02, 0.02]  # integrate only in contact (0: always)
  max_step: [0.003, 0.003, 0.003, 0.02, 0.02, 0.02]  # largest increment per step, m and rad
  integral_limit: [0.001, 0.001, 0.001, 0.01, 0.01, 0.01]  # anti-windup, m and rad per step
  max_input_wrench: [60, 60, 60, 2, 2, 2]             # measured wrench beyond this: a sensor fault
  max_target_distance_m: 1.0            # a target farther than this from the TCP: a fault
  max_increment: [1.0, 1.0, 1.0, 3.15, 3.15, 3.15]   # received dX^L beyond this: invalid
  gripper_max_opening_m: 0.08           # the gripper's opening range (references are clamped)
  gripper_force_limit_n: 20             # squeeze limit sent with every position command
)";

namespace {

nodes::FollowerNodeParams follower_params(const rt::Config &c, const apps::CommonSettings &s) {
  nodes::FollowerNodeParams p;
  p.timing = s.timing;
  control::FollowerParams &f = p.controller;
  f.stiffness = apps::vec6_key(c, "follower.K", true);
  f.damping = apps::vec6_key(c, "follower.B", true);
  f.tau_v_s = apps::num_key(c, "follower.tau_v_s", 0, 10);
  const std::string d = c.choice("follower.damping_on", {"velocity", "velocity_error"});
  f.damping_on = d == "velocity" ? control::DampingOn::Velocity : control::DampingOn::VelocityError;
  f.kp = apps::vec6_key(c, "follower.kp", true);
  f.ki = apps::vec6_key(c, "follower.ki", true);
  f.kd = apps::vec6_key(c, "follower.kd", true);
  f.contact_wrench = apps::vec6_key(c, "follower.contact_wrench", true);
  f.max_step = apps::vec6_key(c, "follower.max_step");
  f.integral_limit = apps::vec6_key(c, "follower.integral_limit", true);
  f.max_input_wrench = apps::vec6_key(c, "follower.max_input_wrench");
  f.max_target_distance_m = apps::num_key(c, "follower.max_target_distance_m", 1e-6, 100);
  f.rate_hz = s.loop_rate_hz;
  p.max_increment = apps::vec6_key(c, "follower.max_increment");
  p.gripper_max_opening_m = apps::num_key(c, "follower.gripper_max_opening_m", 1e-6, 10);
  p.gripper_force_limit_n = apps::num_key(c, "follower.gripper_force_limit_n", 1e-6, 1e4);
  const control::ParamError e = p.validate();
  if (!e.ok()) throw rt::ConfigError("follower parameters: " + e.message());
  return p;
}

struct Follower {
  using Node = nodes::FollowerNode;
  using Inputs = nodes::FollowerNodeInputs;
  using Params = nodes::FollowerNodeParams;
  using InLcm = d6lcm::teleop_setpoint_t;
  using OutLcm = d6lcm::teleop_feedback_t;
  static constexpr const char *kName = "d6-follower";
  static constexpr const char *kAbout =
      "d6-follower: the follower's impedance node. Runs the Delta6 impedance loop at loop.rate_hz on the latest\n"
      "<prefix>DELTA6_SAMPLE, ARM_STATE and GRIPPER_STATE towards X^F_0 + dX^L of the received TELEOP_SETPOINT,\n"
      "publishes ARM_COMMAND and GRIPPER_COMMAND (the gripper's position reference), and sends TELEOP_FEEDBACK\n"
      "(W^F_ext, grip force) at teleop.rate_hz through the network model.\n"
      "Exit: 0 stopped, 1 run-time failure, 2 usage/config error.";
  static constexpr const char *kDefaultsYaml = kFollowerDefaultsYaml;
  static constexpr const char *kInChannel = "TELEOP_SETPOINT";
  static constexpr const char *kOutChannel = "TELEOP_FEEDBACK";
  static constexpr const char *kStale = "stale (target held)";
  static Params params(const rt::Config &c, const apps::CommonSettings &s) { return follower_params(c, s); }
  static void offer(Node &n, const InLcm &m, int64_t arrival_ns, uint64_t &unrepresentable) {
    nodes::TeleopSetpoint sp;
    if (apps::from_lcm(m, sp))
      n.offer_setpoint(sp, arrival_ns);
    else
      ++unrepresentable;
  }
  static std::optional<OutLcm> produce(Node &n, const Inputs &in, int64_t now_ns) {
    if (const auto m = n.feedback(in, now_ns)) return apps::to_lcm(*m);
    return std::nullopt;
  }
  static bool fresh(const nodes::FollowerNodeOutput &o) { return o.target_fresh; }
};

}  // namespace

int main(int argc, char **argv) { return apps::node_main<Follower>(argc, argv); }
