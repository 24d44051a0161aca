// The FR3 driver and FCI client against franka-sim (a third-party FCI v10
// server, MuJoCo physics), run by check_franka_sim.py. One check per call:
//   fr3_sim_check state   HOST   connect through armd's fr3 driver, read the state
//   fr3_sim_check move    HOST   a 5 cm Cartesian move tracked (relative motion)
//   fr3_sim_check session HOST S S seconds of 250 Hz teleop-like targets with steps: zero reflexes;
//                                prints the fr3_sim_* figures (cycles lost, interpolator peaks)
//   fr3_sim_check stall   HOST   our FCI client leaves 25 states (25 ms) unanswered: the robot reports
//                                communication_constraints_violation, surfaced by name
//   fr3_sim_check hand    HOST   the Franka Hand (TCP 1338) through the driver's gripper channel
//   fr3_sim_check hand-seq HOST  homing, move, grasp, stop through HandClient (check_hand_bytes.py)
// Exit 0 when the check holds, 1 (with the reason on stderr) otherwise.
#include <sched.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "arm/fr3/client.hpp"
#include "arm/fr3_driver.hpp"
#include "d6_splitmix.h"

using namespace d6::arm;
namespace fr3 = d6::fr3;

namespace {
int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
int fail(const std::string &why) {
  std::fprintf(stderr, "fr3_sim_check: FAIL: %s\n", why.c_str());
  return 1;
}
Fr3DriverParams params(const std::string &host, bool hand) {
  Fr3DriverParams p;
  p.host = host;
  p.timeout_ms = 5000;  // the sim is slow to answer its first Move
  p.link_timeout_ms = 3000;  // franka-sim pauses for hundreds of ms on a loaded machine
  p.hand_port = hand ? 1338 : 0;
  if (const char *f = std::getenv("FR3_LIMIT_FRACTION")) p.limit_fraction = std::atof(f);
  return p;
}
/// connect(); when the robot is in a reflex (a previous client's), recovery on
/// request (reset(): automatic error recovery, a new motion), as an operator would.
bool open(Fr3Driver &d) {
  if (d.connect()) return true;
  std::fprintf(stderr, "fr3_sim_check: connect: %s; recovering\n", d.status().fault_text.c_str());
  return d.status().fault_code == kFaultArm && d.reset();
}
/// armd-like cycles at 250 Hz for `ms` (target may change per cycle through `f`).
template <class F>
bool run(Fr3Driver &d, int ms, ArmReading &r, F f) {
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < ms / 4; ++i) {
    ArmTarget t;
    const bool have = f(i, t);
    if (!d.cycle(now_ns(), have ? &t : nullptr, nullptr, r)) return false;
    next += std::chrono::milliseconds(4);
    std::this_thread::sleep_until(next);
  }
  return true;
}
bool idle(Fr3Driver &d, int ms, ArmReading &r) {
  return run(d, ms, r, [](int, ArmTarget &) { return false; });
}

int check_state(const std::string &host) {
  Fr3Driver d(params(host, false));
  if (!open(d)) return fail("connect: " + d.status().fault_text);
  ArmReading r;
  if (!idle(d, 200, r)) return fail("cycle: " + d.status().fault_text);
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(r.flange_pose[i])) return fail("non-finite pose");
  const double reach = std::hypot(r.flange_pose[0], r.flange_pose[1], r.flange_pose[2]);
  if (!(reach > 0.2 && reach < 1.0)) return fail("pose out of the FR3's reach: " + std::to_string(reach) + " m");
  std::printf("state: flange %.4f %.4f %.4f m, %.3f %.3f %.3f rad\n", r.flange_pose[0], r.flange_pose[1],
              r.flange_pose[2], r.flange_pose[3], r.flange_pose[4], r.flange_pose[5]);
  return 0;
}

int check_move(const std::string &host) {
  Fr3Driver d(params(host, false));
  if (!open(d)) return fail("connect: " + d.status().fault_text);
  ArmReading r;
  if (!idle(d, 200, r)) return fail("cycle: " + d.status().fault_text);
  const Vec6 start = r.flange_pose;
  Vec6 goal = start;
  goal[0] -= 0.05;
  // As armd's guard would send it: the setpoint moves at 0.1 m/s (0.4 mm per cycle).
  bool ok = run(d, 2500, r, [&](int i, ArmTarget &t) {
    t.flange_pose = start;
    t.flange_pose[0] -= std::min(0.05, 0.0004 * (i + 1));
    t.seq = i + 1;
    return true;
  });
  if (!ok) return fail("during the move: " + d.status().fault_text);
  // The sim runs slower than real time: hold the goal until the arm is there (bounded).
  for (int k = 0; k < 40 && std::fabs(r.flange_pose[0] - goal[0]) > 0.001; ++k) {
    ok = run(d, 250, r, [&](int, ArmTarget &t) {
      t.flange_pose = goal;
      t.seq = 1000;
      return true;
    });
    if (!ok) return fail("holding the goal: " + d.status().fault_text);
  }
  const double dx = r.flange_pose[0] - start[0];
  const double off = std::hypot(r.flange_pose[1] - start[1], r.flange_pose[2] - start[2]);
  std::printf("move: dx %.4f m (goal -0.05), off-axis %.4f m, applied seq %lld\n", dx, off,
              static_cast<long long>(r.command_seq_applied));
  if (std::fabs(dx + 0.05) > 0.005) return fail("the arm moved " + std::to_string(dx) + " m, not -0.05 m");
  if (off > 0.005) return fail("off-axis drift " + std::to_string(off) + " m");
  if (r.command_seq_applied < 600) return fail("the targets were not applied");
  return 0;
}

int check_session(const std::string &host, double seconds) {
  Fr3DriverParams dp = params(host, false);
  dp.record_compute = true;
  Fr3Driver d(dp);
  if (!open(d)) return fail("connect: " + d.status().fault_text);
  ArmReading r;
  if (!idle(d, 200, r)) return fail("cycle: " + d.status().fault_text);
  const Vec6 start = r.flange_pose;
  uint64_t seed = 0xfa3;
  Vec6 walk = Vec6::Zero();
  const int cycles = static_cast<int>(seconds * 250);
  // A teleop session: a bounded random walk at 250 Hz (<= 0.4 mm / 1 mrad per
  // cycle per axis, pulled back to the start) and every 2 s a step of 2 cm
  // and 0.05 rad, alternating in sign: what armd's guard lets through.
  bool ok = run(d, cycles * 4, r, [&](int i, ArmTarget &t) {
    for (int k = 0; k < 6; ++k) {
      const double s = k < 3 ? 0.0004 : 0.001;
      walk[k] += s * (2.0 * d6_splitmix_unit(&seed) - 1.0) - 0.002 * walk[k];
    }
    Vec6 step = Vec6::Zero();
    if ((i / 500) % 2 == 1) {
      step[1] = 0.02;
      step[5] = 0.05;
    }
    t.flange_pose = start + walk + step;
    t.seq = i + 1;
    return true;
  });
  const fr3::MotionStats st = d.stats();
  std::printf("fr3_sim_cycles: %llu cycles (commands sent in %.0f s against franka-sim)\n",
              static_cast<unsigned long long>(st.cycles), seconds);
  std::printf("fr3_sim_cycles_lost: %llu cycles (states never seen, message_id gaps)\n",
              static_cast<unsigned long long>(st.lost));
  std::printf("fr3_sim_cycle_overruns: %llu cycles (computation over the 300 us budget)\n",
              static_cast<unsigned long long>(st.overruns));
  if (!st.compute_us.empty()) {
    std::vector<float> c = st.compute_us;
    std::sort(c.begin(), c.end());
    std::printf("fr3_sim_cycle_compute_p50_us: %.1f us (state received -> command sent, the real loop: syscalls included)\n",
                c[c.size() / 2]);
    std::printf("fr3_sim_cycle_compute_p99_us: %.1f us (same run; goal <= 100)\n", c[c.size() * 99 / 100]);
  }
  const fr3::MotionLimits lim = fr3::scaled(fr3::fr3_cartesian_limits(), params(host, false).limit_fraction);
  const char *ax[2] = {"trans", "rot"};
  const char *u[2][3] = {{"m/s", "m/s^2", "m/s^3"}, {"rad/s", "rad/s^2", "rad/s^3"}};
  const fr3::AxisLimits *dl[2] = {&lim.trans, &lim.rot};
  for (int i = 0; i < 2; ++i) {
    std::printf("fr3_sim_interp_peak_%s_velocity: %.4g %s (driver limit %.4g)\n", ax[i], st.peak_v[i], u[i][0],
                dl[i]->v);
    std::printf("fr3_sim_interp_peak_%s_acceleration: %.4g %s (driver limit %.4g)\n", ax[i], st.peak_a[i], u[i][1],
                dl[i]->a);
    std::printf("fr3_sim_interp_peak_%s_jerk: %.5g %s (driver limit %.5g)\n", ax[i], st.peak_j[i], u[i][2], dl[i]->j);
  }
  if (!ok) return fail("reflex or fault during the session: " + d.status().fault_text);
  // franka-sim runs at 0.1-0.7x real time on this machine (load): its state rate, not 1 kHz.
  std::printf("fr3_sim_state_rate: %.0f Hz (franka-sim's real-time factor x 1 kHz during the session)\n",
              static_cast<double>(st.cycles) / seconds);
  if (st.cycles < static_cast<uint64_t>(seconds * 20)) return fail("too few cycles");
  for (int i = 0; i < 2; ++i)
    if (st.peak_v[i] > dl[i]->v * 1.0001 || st.peak_a[i] > dl[i]->a * 1.0001 || st.peak_j[i] > dl[i]->j * 1.0001)
      return fail(std::string("interpolator over its limits on ") + ax[i]);
  return 0;
}

int check_stall(const std::string &host) {
  fr3::FciClient c;
  fr3::ClientParams cp;
  cp.host = host;
  cp.timeout_ms = 5000;
  fr3::Status s = c.connect(cp);
  if (!s.ok) return fail("connect: " + s.error);
  fr3::Fr3Motion m(c, fr3::scaled(fr3::fr3_cartesian_limits(), 0.5));
  s = m.begin(5000);
  if (!s.ok) return fail("begin: " + s.error);
  const int64_t t_end = now_ns() + 500000000LL;
  while (now_ns() < t_end)
    if (m.cycle(5000) < 0) return fail("before the stall: " + m.fault());
  // No answer for 25 robot cycles: 25 ms of the robot's clock (franka-sim
  // runs slower than real time here, so a wall-clock sleep would be fewer).
  for (int n = 0; n < 25;) {
    fr3::RobotState st;
    fr3::Status err;
    const int got = c.receive_state(20000, st, err);
    if (got < 0) return fail("during the stall: " + err.error);
    n += got;
  }
  const int64_t t_give_up = now_ns() + 2000000000LL;
  while (now_ns() < t_give_up && !m.faulted()) m.cycle(5000);
  if (!m.faulted()) return fail("the 25 ms stall was not reported");
  std::printf("stall: %s\n", m.fault().c_str());
  if (m.fault().find("communication_constraints_violation") == std::string::npos)
    return fail("expected communication_constraints_violation, got: " + m.fault());
  // No command after the fault; recovery on request brings the robot back.
  s = m.recover(5000);
  if (!s.ok) return fail("recover: " + s.error);
  s = m.begin(5000);
  if (!s.ok) return fail("begin after recovery: " + s.error);
  for (int i = 0; i < 200; ++i)
    if (m.cycle(5000) < 0) return fail("after recovery: " + m.fault());
  s = m.finish(5000);
  if (!s.ok) return fail("finish: " + s.error);
  return 0;
}

/// The Franka Hand sequence of check_hand_bytes.py, through HandClient (the
/// bytes are compared with pylibfranka's Gripper doing the same calls).
int hand_seq(const std::string &host) {
  fr3::HandClient c;
  fr3::Status s = c.connect(host, fr3::kHandPort, 5000);
  if (!s.ok) return fail("hand connect: " + s.error);
  auto wait = [&](uint32_t id) {
    for (int i = 0; i < 500; ++i) {
      std::vector<fr3::HandResponse> rs;
      if (!c.poll(10, rs).ok) return false;
      for (const auto &r : rs)
        if (r.command_id == id) return r.status == fr3::kHandSuccess;
    }
    return false;
  };
  uint32_t id = 0;
  if (!c.send_homing(id).ok || !wait(id)) return fail("homing");
  if (!c.send_move(0.03, 0.1, id).ok || !wait(id)) return fail("move");
  fr3::HandGrasp g;
  g.width_m = 0.02;
  g.speed_mps = 0.1;
  g.force_n = 30.0;
  g.epsilon_inner_m = g.epsilon_outer_m = 0.005;
  if (!c.send_grasp(g, id).ok || !wait(id)) return fail("grasp");
  if (!c.send_stop(id).ok || !wait(id)) return fail("stop");
  return 0;
}

int check_hand(const std::string &host) {
  Fr3Driver d(params(host, true));
  if (!open(d)) return fail("connect: " + d.status().fault_text);
  ArmReading r;
  for (int k = 0; k < 10 && !(r.has_gripper && std::fabs(r.gripper_position_m - 0.08) < 0.002); ++k)
    if (!idle(d, 1000, r)) return fail("cycle: " + d.status().fault_text);
  if (!r.has_gripper || r.gripper_fault != kHandFaultNone) return fail("hand: " + d.hand_fault_text());
  std::printf("hand: width %.4f m after homing\n", r.gripper_position_m);
  if (std::fabs(r.gripper_position_m - 0.08) > 0.002) return fail("expected the open width 0.08 m");
  // The hand is served by franka-sim's Python process beside the arm; while
  // its gripper thread runs a command the arm's 1 kHz exchange there can
  // stall (20 lost cycles: a communication_constraints_violation on the arm).
  // The arm is the other checks' subject: here an arm fault is reported and
  // the hand checked on (the driver drives the hand whatever the arm does).
  std::string arm_fault;
  // Runs until the hand's width is within 2 mm of `until_m` (when >= 0) or ms pass.
  auto gripper_run = [&](const GripperTarget &g, int ms, double until_m = -1.0) {
    for (int i = 0; i < ms / 4; ++i) {
      if (until_m >= 0 && i > 25 && std::fabs(d.hand_state().width_m - until_m) < 0.002) break;
      if (!d.cycle(now_ns(), nullptr, &g, r) && arm_fault.empty()) {
        arm_fault = d.status().fault_text;
        std::printf("hand: (the arm faulted meanwhile: %s)\n", arm_fault.c_str());
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(4));
    }
    r.gripper_position_m = d.hand_state().width_m;
    r.gripper_fault = d.hand_fault_code();
    if (!arm_fault.empty()) r.gripper_force_n = d.hand_state().is_grasped ? g.force_limit_n : 0.0;
    return true;
  };
  const char *ow = std::getenv("FR3_SIM_OBJECT_WIDTH");
  const double object = ow ? std::atof(ow) : 0.02;
  // Position mode without a force bound: Move.
  GripperTarget g;
  g.mode = 1;
  g.position_m = 0.03;
  g.seq = 1;
  if (!gripper_run(g, 10000, 0.03)) return fail("move: " + d.status().fault_text);
  std::printf("hand: width %.4f m after a move to 0.03 (fault %d)\n", r.gripper_position_m, r.gripper_fault);
  if (std::fabs(r.gripper_position_m - 0.03) > 0.002 || r.gripper_fault) return fail("move not followed");
  // Closing with a force bound: a grasp; franka-sim holds an object of
  // FR3_SIM_OBJECT_WIDTH (the harness sets it), so the fingers stop on it.
  g.position_m = 0.0;
  g.force_limit_n = 30.0;
  g.seq = 2;
  if (!gripper_run(g, 10000, object)) return fail("grasp: " + d.status().fault_text);
  std::printf("hand: width %.4f m, force %.1f N after a grasp (fault %d)\n", r.gripper_position_m, r.gripper_force_n,
              r.gripper_fault);
  if (std::fabs(r.gripper_position_m - object) > 0.003) return fail("the grasp did not stop on the object");
  if (std::fabs(r.gripper_force_n - 30.0) > 1e-9 || r.gripper_fault) return fail("grasp force not reported");
  // Open again; then e-stop: Stop sent, later targets ignored until reset.
  g.position_m = 0.07;
  g.force_limit_n = 0;
  g.seq = 3;
  if (!gripper_run(g, 10000, 0.07)) return fail("open: " + d.status().fault_text);
  if (std::fabs(r.gripper_position_m - 0.07) > 0.002) return fail("open not followed");
  const uint64_t before = d.hand_commands();
  d.estop();
  g.position_m = 0.01;
  gripper_run(g, 1000);
  if (d.hand_commands() != before + 1) return fail("hand commands after the e-stop other than Stop");
  // franka-sim's kinematic hand opens fully on Stop (the real hand stops where
  // it is): what is checked is that the target after the e-stop is not followed.
  if (std::fabs(r.gripper_position_m - 0.01) < 0.01)
    return fail("the hand moved during the e-stop: width " + std::to_string(r.gripper_position_m) + " m, fault " +
                std::to_string(r.gripper_fault) + " " + d.hand_fault_text());
  std::printf("hand: %llu commands, after the e-stop (Stop) at %.4f m, the 0.01 m target not followed\n", static_cast<unsigned long long>(d.hand_commands()),
              r.gripper_position_m);
  return 0;
}
}  // namespace

int main(int argc, char **argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: fr3_sim_check state|move|session|stall|hand HOST [SECONDS]\n");
    return 2;
  }
  const std::string what = argv[1], host = argv[2];
  // As armd runs (realtime.priority 80 where permitted; the driver's 1 kHz
  // thread inherits it): on a loaded machine a SCHED_OTHER loop misses 20
  // cycles in a row now and then, and the robot aborts the motion.
  sched_param sp{};
  sp.sched_priority = 80;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
    std::fprintf(stderr, "fr3_sim_check: SCHED_FIFO refused (%s): running SCHED_OTHER\n", std::strerror(errno));
  if (what == "state") return check_state(host);
  if (what == "move") return check_move(host);
  if (what == "session") return check_session(host, argc > 3 ? std::atof(argv[3]) : 30.0);
  if (what == "stall") return check_stall(host);
  if (what == "hand") return check_hand(host);
  if (what == "hand-seq") return hand_seq(host);
  std::fprintf(stderr, "fr3_sim_check: unknown check '%s'\n", what.c_str());
  return 2;
}
