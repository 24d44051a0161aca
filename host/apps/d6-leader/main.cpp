// d6-leader: the leader side's application node. The admittance loop
// (host/nodes LeaderNode) at f_admt on the latest DELTA6_SAMPLE / ARM_STATE /
// GRIPPER_STATE of its host bus, publishing ARM_COMMAND and GRIPPER_COMMAND
// (force reference ς̂); TELEOP_SETPOINT out at f_tele through the network
// model, TELEOP_FEEDBACK in (validated, held, watchdog).
#include "apps/common/node_main.hpp"
#include "nodes/leader.hpp"

using namespace d6;

constexpr const char *kLeaderDefaultsYaml = R"(
leader:
  B: [60, 60, 100, 0.3, 0.3, 0.2]        # B^L, N*s/m and N*m*s/rad (Table II)
  max_twist: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]  # admittance twist clamp, m/s and rad/s
  notch:
    enabled: true
    f0_hz: 1.0                            # Table II: 1 Hz / 1.2 / 0.27, all axes
    kappa: 1.2
    lambda: 0.27
  max_render_wrench: [10, 10, 10, 0.25, 0.25, 0.25]  # rendered reference saturation, N and N*m
  max_input_wrench: [60, 60, 60, 2, 2, 2]            # hand wrench beyond this: a sensor fault
  max_feedback_wrench: [60, 60, 60, 2, 2, 2]         # received W^F_ext beyond this: invalid
  gripper_max_force_n: 20                            # largest force reference rendered on the handle
delta6:
  k_s_nm_per_rad: 0.64                  # Table II
  variant: original                     # original | double-springs-roll-pitch
)";

namespace {

nodes::LeaderNodeParams leader_params(const rt::Config &c, const apps::CommonSettings &s) {
  nodes::LeaderNodeParams p;
  p.timing = s.timing;
  p.controller.admittance.damping = apps::vec6_key(c, "leader.B");
  p.controller.admittance.max_twist = apps::vec6_key(c, "leader.max_twist");
  p.controller.notch.sample_rate_hz = s.loop_rate_hz;
  p.controller.notch.f0_hz = geometry::Vec6::Constant(apps::num_key(c, "leader.notch.f0_hz", 1e-3, 0.45 * s.loop_rate_hz));
  p.controller.notch.kappa = geometry::Vec6::Constant(apps::num_key(c, "leader.notch.kappa", 1e-6, 1e6));
  p.controller.notch.lambda = geometry::Vec6::Constant(
      c.flag("leader.notch.enabled") ? apps::num_key(c, "leader.notch.lambda", 0, 1) : 0.0);
  p.controller.render.max_render_wrench = apps::vec6_key(c, "leader.max_render_wrench");
  p.controller.max_input_wrench = apps::vec6_key(c, "leader.max_input_wrench");
  p.max_feedback_wrench = apps::vec6_key(c, "leader.max_feedback_wrench");
  p.gripper_max_force_n = apps::num_key(c, "leader.gripper_max_force_n", 1e-6, 1e4);
  d6_params_default(&p.controller.render.delta6);
  p.controller.render.delta6.k_s_nm_per_rad = apps::num_key(c, "delta6.k_s_nm_per_rad", 1e-6, 1e3);
  const std::string v = c.choice("delta6.variant", {"original", "double-springs-roll-pitch"});
  if (d6_variant_from_name(v.c_str(), &p.controller.render.delta6.variant) != D6_OK)
    throw rt::ConfigError("delta6.variant: unknown variant '" + v + "'");
  const control::ParamError e = p.validate();
  if (!e.ok()) throw rt::ConfigError("leader parameters: " + e.message());
  return p;
}

struct Leader {
  using Node = nodes::LeaderNode;
  using Inputs = nodes::LeaderNodeInputs;
  using Params = nodes::LeaderNodeParams;
  using InLcm = d6lcm::teleop_feedback_t;
  using OutLcm = d6lcm::teleop_setpoint_t;
  static constexpr const char *kName = "d6-leader";
  static constexpr const char *kAbout =
      "d6-leader: the leader's admittance node. Runs the Delta6 admittance loop at loop.rate_hz on the latest\n"
      "<prefix>DELTA6_SAMPLE, ARM_STATE and GRIPPER_STATE, publishes ARM_COMMAND and GRIPPER_COMMAND (the\n"
      "handle's force reference), sends TELEOP_SETPOINT at teleop.rate_hz through the network model and\n"
      "renders the follower's TELEOP_FEEDBACK. Exit: 0 stopped, 1 run-time failure, 2 usage/config error.";
  static constexpr const char *kDefaultsYaml = kLeaderDefaultsYaml;
  static constexpr const char *kInChannel = "TELEOP_FEEDBACK";
  static constexpr const char *kOutChannel = "TELEOP_SETPOINT";
  static constexpr const char *kStale = "stale (reference zeroed)";
  static Params params(const rt::Config &c, const apps::CommonSettings &s) { return leader_params(c, s); }
  static void offer(Node &n, const InLcm &m, int64_t arrival_ns, uint64_t &unrepresentable) {
    nodes::TeleopFeedback f;
    if (apps::from_lcm(m, f))
      n.offer_feedback(f, arrival_ns);
    else
      ++unrepresentable;
  }
  static std::optional<OutLcm> produce(Node &n, const Inputs &in, int64_t now_ns) {
    if (const auto m = n.setpoint(in, now_ns)) return apps::to_lcm(*m);
    return std::nullopt;
  }
  static bool fresh(const nodes::LeaderNodeOutput &o) { return o.reference_fresh; }
};

}  // namespace

int main(int argc, char **argv) { return apps::node_main<Leader>(argc, argv); }
