#include "control/inverse_force_map.hpp"

#include <cmath>

namespace d6 {
namespace control {

InverseForceMapParams::InverseForceMapParams() {
  d6_params_default(&delta6);
  d6_solver_opts_default(&solver);
}

ParamError InverseForceMapParams::validate() const {
  if (d6_params_validate(&delta6) != D6_OK)
    return ParamError::bad("delta6", "d6_params_validate failed");
  if (solver.max_iterations < 1 || solver.max_iterations > 1000)
    return ParamError::bad("solver.max_iterations", "must be in [1, 1000]");
  ParamError e = detail::check_positive("solver.tol_force_n", solver.tol_force_n);
  if (!e.ok()) return e;
  e = detail::check_positive("solver.tol_moment_nm", solver.tol_moment_nm);
  if (!e.ok()) return e;
  return detail::check_positive("max_render_wrench", max_render_wrench);
}

ParamError InverseForceMap::configure(const InverseForceMapParams &p) {
  ParamError e = p.validate();
  if (!e.ok()) return e;
  Vec6 pose;
  if (d6_neutral_pose(&p.delta6, pose.data()) != D6_OK || !all_finite(pose))
    return ParamError::bad("delta6", "forward kinematics fails at the neutral pose");
  params_ = p;
  neutral_pose_ = pose;
  reset();
  return e;
}

void InverseForceMap::reset() {
  last_ = RenderTarget{};
  last_.delta6_pose = neutral_pose_;
}

const RenderTarget &InverseForceMap::solve(const Vec6 &wrench_tcp) {
  Vec6 w = wrench_tcp;
  bool saturated = false;
  for (int i = 0; i < 6; ++i) {
    const double lim = params_.max_render_wrench[i];
    if (w[i] > lim) {
      w[i] = lim;
      saturated = true;
    } else if (w[i] < -lim) {
      w[i] = -lim;
      saturated = true;
    }
  }
  double theta[6];
  Vec6 pose;
  d6_solver_info_t info{0, 0.0};
  const d6_status_t st = d6_inverse_wrench(&params_.delta6, w.data(), last_.theta_rad.data(),
                                           &params_.solver, theta, pose.data(), &info);
  last_.status = st;
  last_.iterations = info.iterations;
  last_.saturated = saturated;
  if (st == D6_OK && all_finite(pose)) {
    for (int i = 0; i < 6; ++i) last_.theta_rad[static_cast<std::size_t>(i)] = theta[i];
    last_.delta6_pose = pose;
    last_.wrench_rendered = w;
    last_.held = false;
  } else {
    last_.held = true;  // keep theta, pose and rendered wrench of the last good solution
  }
  return last_;
}

}  // namespace control
}  // namespace d6
