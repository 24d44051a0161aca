// bench-control: median time per control step of the leader and follower
// controllers on realistic input sequences (a 1.5 Hz haptic reference and
// hand wrench; a 1.5 Hz, 10 mm follower target in free space), so the warm-
// started inverse wrench solve takes its usual number of iterations.
// Goals (issue 4): leader_step_ns ≤ 20 000, follower_step_ns ≤ 10 000.
#include <cmath>
#include <vector>

#include "control/follower.hpp"
#include "control/leader.hpp"
#include "control/notch.hpp"
#include "d6_bench.h"
#include "netem/netem.hpp"

using namespace d6::control;

namespace {
constexpr double kDt = 1.0 / 150.0;
constexpr double kPi = 3.14159265358979323846;
constexpr int kSeq = 1500;  // 10 s at 150 Hz
constexpr int kBatch = 1000, kRepeats = 201;

Vec6 neutral_pose() {
  d6_params_t m;
  d6_params_default(&m);
  Vec6 n;
  if (d6_neutral_pose(&m, n.data()) != D6_OK) std::abort();
  return n;
}

struct LeaderCtx {
  LeaderController c;
  std::vector<LeaderInput> in;
  int k = 0;
};
void leader_step(void *p) {
  auto *x = static_cast<LeaderCtx *>(p);
  const LeaderCommand &cmd = x->c.step(x->in[static_cast<std::size_t>(x->k)], kDt);
  d6_bench_sink(cmd.flange.pose[2]);
  if (++x->k == kSeq) x->k = 0;
}

struct FollowerCtx {
  FollowerController c;
  std::vector<FollowerInput> in;
  int k = 0;
};
void follower_step(void *p) {
  auto *x = static_cast<FollowerCtx *>(p);
  const FollowerCommand &cmd = x->c.step(x->in[static_cast<std::size_t>(x->k)], kDt);
  d6_bench_sink(cmd.flange.pose[2]);
  if (++x->k == kSeq) x->k = 0;
}

struct NotchCtx {
  Notch6 n;
  std::vector<Vec6> in;
  int k = 0;
};
void notch_step(void *p) {
  auto *x = static_cast<NotchCtx *>(p);
  d6_bench_sink(x->n.step(x->in[static_cast<std::size_t>(x->k)])[2]);
  if (++x->k == kSeq) x->k = 0;
}

struct RenderCtx {
  InverseForceMap m;
  std::vector<Vec6> in;
  int k = 0;
};
void render_step(void *p) {
  auto *x = static_cast<RenderCtx *>(p);
  d6_bench_sink(x->m.solve(x->in[static_cast<std::size_t>(x->k)]).delta6_pose[2]);
  if (++x->k == kSeq) x->k = 0;
}

struct NetemCtx {
  d6::netem::Link l{d6::netem::kPoor.link(1)};
  std::int64_t t = 0;
};
void netem_step(void *p) {
  auto *x = static_cast<NetemCtx *>(p);
  d6_bench_sink(static_cast<double>(x->l.transmit(x->t).arrival_ns));
  x->t += 20000000;
}

Vec6 reference(int k) {
  const double s = std::sin(2 * kPi * 1.5 * k * kDt);
  return vec6(0.5 * s, -0.3 * s, 1.0 * s, 0.02 * s, -0.01 * s, 0.01 * s);
}
}  // namespace

int main(void) {
  const Vec6 neutral = neutral_pose();

  // Leader: the reference is a 1.5 Hz, 1 N (z) sinusoid; the hand wrench lags it.
  static LeaderCtx leader;
  leader.c.configure(LeaderParams{});
  leader.c.activate(FrameState::at(vec6(0.3, 0.0, 0.3, kPi, 0, 0)), FrameState::at(neutral));
  for (int k = 0; k < kSeq; ++k) {
    LeaderInput in;
    in.wrench_reference = reference(k);
    in.wrench_hand = reference(k - 10) + vec6(0.2, 0.1, 0.3, 0.005, 0.0, -0.005);
    leader.in.push_back(in);
  }
  d6_bench_report("leader_step_ns", d6_bench_median_ns(leader_step, &leader, kBatch, kRepeats),
                  "ns", kBatch, kRepeats);

  // Follower: a 10 mm, 1.5 Hz z target with the flange where it would be.
  static FollowerCtx follower;
  follower.c.configure(FollowerParams{});
  const Vec6 flange0 = vec6(0.4, 0.0, 0.3, kPi, 0, 0);
  follower.c.activate(FrameState::at(flange0), FrameState::at(neutral));
  const Vec6 x0 = follower.c.tcp_pose_0();
  for (int k = 0; k < kSeq; ++k) {
    const double s = std::sin(2 * kPi * 1.5 * k * kDt);
    FollowerInput in;
    in.flange = FrameState::at(
        flange0 + vec6(0, 0, 0.009 * std::sin(2 * kPi * 1.5 * (k - 3) * kDt), 0, 0, 0));
    in.delta6 = FrameState::at(neutral + vec6(0.0002 * s, 0, 0.0003 * s, 0.001 * s, 0, 0));
    in.wrench = vec6(0.1 * s, 0, 0.2 * s, 0.001 * s, 0, 0);
    in.tcp_target = pose_compose(x0, vec6(0, 0, 0.01 * s, 0, 0, 0.02 * s));
    follower.in.push_back(in);
  }
  d6_bench_report("follower_step_ns",
                  d6_bench_median_ns(follower_step, &follower, kBatch, kRepeats), "ns", kBatch,
                  kRepeats);

  // Components of the leader step.
  static NotchCtx notch;
  notch.n.configure(NotchParams{});
  static RenderCtx render;
  render.m.configure(InverseForceMapParams{});
  for (int k = 0; k < kSeq; ++k) {
    notch.in.push_back(reference(k));
    render.in.push_back(reference(k));
  }
  d6_bench_report("notch6_step_ns", d6_bench_median_ns(notch_step, &notch, kBatch, kRepeats), "ns",
                  kBatch, kRepeats);
  d6_bench_report("inverse_force_map_warm_ns",
                  d6_bench_median_ns(render_step, &render, kBatch, kRepeats), "ns", kBatch,
                  kRepeats);
  static NetemCtx net;
  d6_bench_report("netem_transmit_ns", d6_bench_median_ns(netem_step, &net, kBatch, kRepeats), "ns",
                  kBatch, kRepeats);
  return 0;
}
