// FR3 driver figures without a robot: 30 s of 250 Hz teleop-like targets
// (a random walk with a 10 cm / 0.3 rad step every 2 s), interpolated at
// 1 kHz. Per cycle the timed computation is what the driver does between a
// state's arrival and its answer: decode the 1377-byte state, step the
// interpolator, encode the 371-byte command. The robot side (encode the
// state, differentiate the commanded poses by backward Euler at 1 ms as the
// FR3 does) is outside the timing. Peaks are against the driver's limits
// (the FR3 table x 0.1, the driver's default) and the table itself.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "arm/fr3/client.hpp"
#include "arm/fr3/fci.hpp"
#include "arm/fr3/interp.hpp"
#include "d6_bench.h"
#include "d6_splitmix.h"

using namespace d6::fr3;

int main() {
  const MotionLimits table = fr3_cartesian_limits();
  const MotionLimits lim = scaled(table, 0.1);  // the fr3 driver's default limit_fraction
  PoseInterpolator ip(lim);
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  start.translation() = Eigen::Vector3d(0.3, 0.0, 0.5);
  ip.reset(start);
  uint64_t seed = 0xbe4c;
  auto uni = [&](double a) { return a * (2.0 * d6_splitmix_unit(&seed) - 1.0); };
  RobotState st;
  st.O_T_EE = column_major_from_pose(start);
  st.O_T_EE_c = st.O_T_EE;
  st.motion_generator_mode = 3;
  st.robot_mode = kModeMove;
  Eigen::Vector3d p = start.translation(), r = Eigen::Vector3d::Zero();
  const int cycles = 30000;
  std::vector<double> us;
  us.reserve(cycles);
  Eigen::Isometry3d prev = start;
  Eigen::Vector3d v[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Vector3d a[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  double pv[2] = {0, 0}, pa[2] = {0, 0}, pj[2] = {0, 0};
  uint8_t sbuf[kRobotStateBytes], cbuf[kRobotCommandBytes];
  for (int k = 0; k < cycles; ++k) {
    if (k % 4 == 0) {
      p += Eigen::Vector3d(uni(1), uni(1), uni(1)) * 0.002;
      r += Eigen::Vector3d(uni(1), uni(1), uni(1)) * 0.004;
      if (k % 2000 == 0 && k > 0) {
        p += Eigen::Vector3d(0.1, 0, 0) * (k % 4000 ? 1 : -1);
        r += Eigen::Vector3d(0, 0, 0.3) * (k % 4000 ? 1 : -1);
      }
    }
    st.message_id = static_cast<uint64_t>(k + 1);
    encode_state(st, sbuf);
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.translation() = p;
    double n = r.norm();
    target.linear() = (n > 0 ? Eigen::AngleAxisd(n, r / n).toRotationMatrix() : Eigen::Matrix3d::Identity()) *
                      start.linear();
    int64_t t0 = d6_bench_now_ns();
    RobotState in;
    Status s = decode_state(sbuf, sizeof sbuf, in);
    ip.set_target(target);
    Eigen::Isometry3d T = ip.step();
    RobotCommand c;
    c.message_id = in.message_id;
    c.O_T_EE_c = column_major_from_pose(T);
    encode_command(c, cbuf);
    int64_t t1 = d6_bench_now_ns();
    if (!s.ok) return 1;
    us.push_back(double(t1 - t0) / 1000.0);
    st.O_T_EE = c.O_T_EE_c;
    // The robot's backward-Euler derivatives of what it was sent.
    Eigen::AngleAxisd dr(T.linear() * prev.linear().transpose());
    Eigen::Vector3d nv[2] = {(T.translation() - prev.translation()) / 0.001, dr.axis() * dr.angle() / 0.001};
    for (int i = 0; i < 2; ++i) {
      Eigen::Vector3d na = (nv[i] - v[i]) / 0.001, nj = (na - a[i]) / 0.001;
      pv[i] = std::max(pv[i], nv[i].norm());
      if (k >= 1) pa[i] = std::max(pa[i], na.norm());
      if (k >= 2) pj[i] = std::max(pj[i], nj.norm());
      v[i] = nv[i];
      a[i] = na;
    }
    prev = T;
  }
  std::vector<double> sorted = us;
  std::sort(sorted.begin(), sorted.end());
  const double p50 = sorted[sorted.size() / 2], p99 = sorted[sorted.size() * 99 / 100];
  printf("fr3_cycle_compute_p50_us: %.2f us (decode state + interpolate + encode command, %d cycles; goal p99 <= 100)\n",
         p50, cycles);
  printf("fr3_cycle_compute_p99_us: %.2f us (same run)\n", p99);
  const char *ax[2] = {"trans", "rot"};
  const char *u[2][3] = {{"m/s", "m/s^2", "m/s^3"}, {"rad/s", "rad/s^2", "rad/s^3"}};
  const AxisLimits *tl[2] = {&table.trans, &table.rot}, *dl[2] = {&lim.trans, &lim.rot};
  for (int i = 0; i < 2; ++i) {
    printf("fr3_interp_peak_%s_velocity: %.4g %s (driver limit %.4g, FR3 limit %.4g; 30 s of 250 Hz targets with steps)\n",
           ax[i], pv[i], u[i][0], dl[i]->v, tl[i]->v);
    printf("fr3_interp_peak_%s_acceleration: %.4g %s (driver limit %.4g, FR3 limit %.4g)\n", ax[i], pa[i], u[i][1],
           dl[i]->a, tl[i]->a);
    printf("fr3_interp_peak_%s_jerk: %.5g %s (driver limit %.5g, FR3 limit %.5g)\n", ax[i], pj[i], u[i][2], dl[i]->j,
           tl[i]->j);
  }
  return 0;
}
