// d6sim world --side leader|follower: one side's ODE world paced by the wall
// clock at f_physics, behind the real processes of that side:
//   encoder counts (text datagrams) -> delta6-virtual (the firmware loop) -> CAN -> delta6d
//   armd --driver sim <-> UDP sim_arm_request_t / sim_arm_reply_t on 127.0.0.1:--arm-port
//   ground truth (sim_truth_t) on <prefix>SIM_TRUTH every physics step, health at 1 Hz.
#include "d6sim/world_cmd.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "d6lcm/sim_arm_reply_t.hpp"
#include "d6lcm/sim_arm_request_t.hpp"
#include "d6lcm/sim_truth_t.hpp"
#include "d6sim/experiments.hpp"
#include "d6sim/session.hpp"
#include "runtime/bus.hpp"
#include "runtime/clock.hpp"
#include "runtime/health.hpp"
#include "runtime/lcm_decode.hpp"
#include "runtime/loop.hpp"
#include "runtime/process.hpp"
#include "runtime/report.hpp"
#include "world/gripper.hpp"

namespace d6sim {

namespace rt = d6::rt;

namespace {

const char *kWorldDefaults = R"(# d6sim world: process settings (the physics come from params.yaml: --params, --set sim.KEY=VALUE)
lcm:
  url: "udpm://239.255.76.67:7667?ttl=0"
  prefix: ""              # prepended to every channel (SIM_TRUTH, HEALTH), e.g. "L."
world:
  side: leader            # leader | follower (--side)
  arm_port: 0             # UDP port on 127.0.0.1 of the sim arm link (--arm-port), 1..65535
  counts: ""              # udp:HOST:PORT of delta6-virtual's --counts (--counts); "" sends none
  zero_counts: [0, 0, 0, 0, 0, 0]  # delta6-virtual's stored zero offsets (raw counts at the neutral pose)
  seed: 1                 # encoder noise seed
  arm_link_timeout_s: 0.1 # no request for this long: health degraded (arm link silent)
  rt_priority: 70         # SCHED_FIFO priority where permitted
)";

/// The error a malformed --counts/world.counts gets.
ConfigError counts_error(const std::string &v) {
  return ConfigError("bad value '" + v + "' for world.counts: expected udp:HOST:PORT or \"\"");
}

sockaddr_in parse_udp_target(const std::string &v) {
  if (v.rfind("udp:", 0) != 0) throw counts_error(v);
  const std::string rest = v.substr(4);
  const size_t c = rest.rfind(':');
  if (c == std::string::npos || c == 0) throw counts_error(v);
  const std::string host = rest.substr(0, c), port = rest.substr(c + 1);
  char *end = nullptr;
  const long pn = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || *end || pn < 1 || pn > 65535) throw counts_error(v);
  addrinfo hints{}, *res = nullptr;
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &res) != 0 || !res) throw counts_error(v);
  sockaddr_in a{};
  std::memcpy(&a, res->ai_addr, sizeof a);
  freeaddrinfo(res);
  a.sin_port = htons(static_cast<uint16_t>(pn));
  return a;
}

struct Fd {
  int fd = -1;
  Fd() = default;
  explicit Fd(int f) : fd(f) {}
  Fd(const Fd &) = delete;
  Fd &operator=(const Fd &) = delete;
  ~Fd() {
    if (fd >= 0) close(fd);
  }
};

bool finite6(const double v[6]) {
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

HandleParams handle_params(const Params &p) {
  HandleParams h;
  const auto r = p.list("gripper.range_m");
  if (r.size() != 2 || !(r[0] < r[1])) throw ConfigError("bad value for gripper.range_m: expected [min, max], min < max");
  h.range_min_m = r[0];
  h.range_max_m = r[1];
  h.mass_kg = p.num("gripper.handle.mass_kg");
  h.finger_k_npm = p.num("gripper.handle.finger_k_npm");
  h.finger_b_nspm = p.num("gripper.handle.finger_b_nspm");
  h.finger_target_m = p.num("gripper.handle.finger_target_m");
  h.max_force_n = p.num("gripper.handle.max_force_n");
  if (!(h.mass_kg > 0)) throw ConfigError("bad value for gripper.handle.mass_kg: must be > 0");
  if (!(h.finger_k_npm >= 0) || !(h.finger_b_nspm >= 0))
    throw ConfigError("bad value for gripper.handle.finger_k_npm/finger_b_nspm: must be >= 0");
  if (!(h.finger_target_m >= h.range_min_m && h.finger_target_m <= h.range_max_m))
    throw ConfigError("bad value for gripper.handle.finger_target_m: must be inside gripper.range_m");
  if (!(h.max_force_n >= 0)) throw ConfigError("bad value for gripper.handle.max_force_n: must be >= 0");
  return h;
}

GripperParams gripper_params(const Params &p) {
  GripperParams g;
  const auto r = p.list("gripper.range_m");
  if (r.size() != 2 || !(r[0] < r[1])) throw ConfigError("bad value for gripper.range_m: expected [min, max], min < max");
  g.range_min_m = r[0];
  g.range_max_m = r[1];
  g.speed_mps = p.num("gripper.parallel.speed_mps");
  g.object_width_m = p.num("gripper.parallel.object_width_m");
  g.object_stiffness_npm = p.num("gripper.parallel.object_stiffness_npm");
  g.default_force_limit_n = p.num("gripper.parallel.default_force_limit_n");
  if (!(g.speed_mps > 0)) throw ConfigError("bad value for gripper.parallel.speed_mps: must be > 0");
  if (!(g.object_width_m >= 0 && g.object_width_m < g.range_max_m))
    throw ConfigError("bad value for gripper.parallel.object_width_m: must be in [0, range max)");
  if (!(g.object_stiffness_npm > 0)) throw ConfigError("bad value for gripper.parallel.object_stiffness_npm: must be > 0");
  if (!(g.default_force_limit_n > 0))
    throw ConfigError("bad value for gripper.parallel.default_force_limit_n: must be > 0");
  return g;
}

void copy6(const Vec6 &v, double out[6]) {
  for (int i = 0; i < 6; ++i) out[i] = v[i];
}

/// One side's world and its I/O. Everything the loop touches lives here.
class SideWorld {
 public:
  SideWorld(const Params &p, const rt::Config &cfg, const std::string &side)
      : side_(side),
        leader_(side == "leader"),
        world_(1.0 / p.num("rates.f_physics_hz")),
        rig_(world_.add_rig(rig_config(p, side, static_cast<uint32_t>(cfg.integer("world.seed", 0, 0xffffffffLL))))),
        bus_(cfg.str("lcm.url")),
        prefix_(cfg.str("lcm.prefix")),
        health_(bus_, "world-" + side, prefix_ + "HEALTH") {
    const auto z = cfg.vec6("world.zero_counts");
    for (int i = 0; i < 6; ++i) {
      if (!(z[i] >= 0 && z[i] <= 16383 && z[i] == std::floor(z[i])))
        throw ConfigError("bad value for world.zero_counts: six integers 0..16383");
      zero_[i] = static_cast<int32_t>(z[i]);
    }
    link_timeout_ns_ = static_cast<int64_t>(1e9 * cfg.num_in("world.arm_link_timeout_s", 0.001, 60.0));
    if (leader_) {
      hp_ = hand_params(p);
      start_delay_s_ = p.num("hand.start_delay_s");
      if (!(start_delay_s_ >= 0) || !std::isfinite(start_delay_s_))
        throw ConfigError("bad value for hand.start_delay_s: must be >= 0");
      hand_.emplace(bilateral_hand(p, rig_.tcp_pose()));
      handle_ = std::make_unique<HandleModel>(handle_params(p));
    } else {
      rig_.add_plate(plate_config(p, rig_.tcp_pose()[2] + p.num("bilateral.plate_depth_m")));
      gripper_ = std::make_unique<ParallelGripper>(gripper_params(p));
    }
    // The sim arm link: one datagram per request on 127.0.0.1:arm_port.
    const long long port = cfg.integer("world.arm_port", 1, 65535);
    arm_sock_.fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (arm_sock_.fd < 0) throw std::runtime_error(std::string("arm link socket: ") + std::strerror(errno));
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<uint16_t>(port));
    if (bind(arm_sock_.fd, reinterpret_cast<sockaddr *>(&a), sizeof a) != 0)
      throw std::runtime_error("arm link: cannot bind 127.0.0.1:" + std::to_string(port) + ": " + std::strerror(errno));
    const std::string counts = cfg.str("world.counts");
    if (!counts.empty()) {
      counts_to_ = parse_udp_target(counts);
      counts_sock_.fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
      if (counts_sock_.fd < 0) throw std::runtime_error(std::string("counts socket: ") + std::strerror(errno));
    }
    spdlog::info("event=start side={} arm_port={} counts=\"{}\" prefix=\"{}\" f_physics_hz={} plate={}", side_, port,
                 counts, prefix_, p.num("rates.f_physics_hz"), leader_ ? "none" : "yes");
  }

  int64_t dt_ns() const { return world_.dt_ns(); }

  /// One wall-clock tick: the hand, one physics step, the sensor's counts, the
  /// arm link's requests (answered with the state after the step), the truth.
  void tick(int64_t now) {
    Vec6 fhand = Vec6::Zero();
    if (leader_) {
      if (hand_start_sim_ns_ >= 0 && world_.t_ns() >= hand_start_sim_ns_)
        hand_t_s_ = 1e-9 * static_cast<double>(world_.t_ns() - hand_start_sim_ns_);
      const Trajectory &tr = hand_->trajectory;
      fhand = hand_wrench(hp_, tr.pose(hand_t_s_), hand_active() ? tr.rate(hand_t_s_) : Vec6::Zero(), rig_.tcp_pose(),
                          rig_.tcp_twist());
      rig_.set_external_wrench(fhand);
      handle_->step(world_.dt_s());
    } else {
      gripper_->step(world_.dt_s());
    }
    world_.step();
    send_counts();
    serve_arm_link(now);
    publish_truth(now, fhand);
  }

  void publish_health(int64_t now, const rt::PeriodicLoop &loop, bool force, int8_t state_override = -1) {
    rt::HealthCounters c;
    c.received = requests_;
    c.invalid = invalid_ + bus_.malformed_total();
    c.late = late_;
    c.deadline_misses = loop.deadline_misses();
    c.period_jitter_p99_us = 1e-3 * static_cast<double>(loop.jitter().percentile_ns(0.99));
    int8_t state = d6lcm::node_health_t::STATE_OK;
    std::string why = "arm link up";
    if (last_request_ns_ == 0) {
      state = d6lcm::node_health_t::STATE_STARTING;
      why = "waiting for the arm link";
    } else if (now - last_request_ns_ > link_timeout_ns_) {
      state = d6lcm::node_health_t::STATE_DEGRADED;
      why = "arm link silent";
    }
    if (state_override >= 0) state = state_override;
    char detail[256];
    std::snprintf(detail, sizeof detail, "%s; sim_t=%.3fs hand=%s ik_failures=%llu invalid_samples=%llu", why.c_str(),
                  world_.t_s(), leader_ ? (hand_active() ? "active" : "waiting") : "none",
                  static_cast<unsigned long long>(rig_.ik_failures()),
                  static_cast<unsigned long long>(rig_.invalid_samples()));
    health_.maybe_publish(now, c, state, detail, force);
  }

  double sim_t_s() const { return world_.t_s(); }
  uint64_t requests() const { return requests_; }
  uint64_t invalid() const { return invalid_; }

 private:
  bool hand_active() const { return hand_start_sim_ns_ >= 0 && world_.t_ns() >= hand_start_sim_ns_; }

  void send_counts() {
    if (counts_sock_.fd < 0) return;
    const int32_t *c = rig_.counts();
    int32_t raw[6];
    for (int i = 0; i < 6; ++i) raw[i] = (zero_[i] + c[i] + 2 * 16384) % 16384;
    char line[96];
    const int n = std::snprintf(line, sizeof line, "%d %d %d %d %d %d\n", raw[0], raw[1], raw[2], raw[3], raw[4], raw[5]);
    if (sendto(counts_sock_.fd, line, static_cast<size_t>(n), 0, reinterpret_cast<const sockaddr *>(&counts_to_),
               sizeof counts_to_) < 0 &&
        errno != EAGAIN && errno != ECONNREFUSED)
      ++send_errors_;
  }

  void serve_arm_link(int64_t now) {
    uint8_t buf[65536];
    for (;;) {
      sockaddr_in from{};
      socklen_t fl = sizeof from;
      const ssize_t n = recvfrom(arm_sock_.fd, buf, sizeof buf, 0, reinterpret_cast<sockaddr *>(&from), &fl);
      if (n < 0) break;  // EAGAIN: nothing more this tick
      d6lcm::sim_arm_request_t rq{};
      if (!d6::rt::decode_exact(rq, buf, static_cast<size_t>(n))) {
        ++invalid_;
        continue;
      }
      ++requests_;
      last_request_ns_ = now;
      if (rq.request_seq <= last_request_seq_ && last_request_seq_ != 0 && rq.request_seq != 0) {
        ++late_;  // a stale or repeated request: answered, but its target is not applied
      } else {
        last_request_seq_ = rq.request_seq;
        apply(rq);
      }
      reply(rq.request_seq, now, from);
    }
  }

  void apply(const d6lcm::sim_arm_request_t &rq) {
    if (rq.has_target) {
      Vec6 target;
      for (int i = 0; i < 6; ++i) target[i] = rq.arm.flange_pose_target_m_rad[i];
      if (!finite6(rq.arm.flange_pose_target_m_rad) || rq.arm.seq < 0 ||
          !rig_.arm().command(target, static_cast<uint64_t>(rq.arm.seq))) {
        ++invalid_;
      } else if (leader_ && rq.arm.seq > 0 && hand_start_sim_ns_ < 0) {
        hand_start_sim_ns_ = world_.t_ns() + static_cast<int64_t>(std::llround(1e9 * start_delay_s_));
        spdlog::info("event=hand_scheduled first_command_seq={} starts_in_s={}", rq.arm.seq, start_delay_s_);
      }
    }
    if (rq.has_gripper) {
      bool ok = false;
      if (leader_ && rq.gripper.mode == d6lcm::gripper_command_t::MODE_FORCE)
        ok = handle_->command_force(rq.gripper.force_target_n);
      else if (!leader_ && rq.gripper.mode == d6lcm::gripper_command_t::MODE_POSITION)
        ok = gripper_->command_position(rq.gripper.position_target_m, rq.gripper.force_limit_n);
      if (!ok) ++invalid_;
    }
  }

  void reply(int64_t request_seq, int64_t now, const sockaddr_in &to) {
    d6lcm::sim_arm_reply_t r;
    r.request_seq = request_seq;
    d6lcm::arm_state_t &s = r.arm;
    s.t_ns = now;
    s.seq = ++state_seq_;
    const Vec6 pose = rig_.arm().reported_pose();
    copy6(pose, s.flange_pose_m_rad);
    const Vec6 &rate = rig_.arm().rate();
    const Vec3 w = omega_from_rates(pose.tail<3>(), rate.tail<3>());
    for (int i = 0; i < 3; ++i) {
      s.flange_twist_mps_radps[i] = rate[i];
      s.flange_twist_mps_radps[3 + i] = w[i];
    }
    s.command_seq_applied = static_cast<int64_t>(rig_.arm().reported_command_seq());
    s.mode = d6lcm::arm_state_t::MODE_POSITION;
    s.guard_flags = d6lcm::arm_state_t::GUARD_NONE;
    s.fault_code = 0;
    d6lcm::gripper_state_t &g = r.gripper;
    g.t_ns = now;
    g.seq = state_seq_;
    g.position_m = leader_ ? handle_->position_m() : gripper_->position_m();
    g.force_n = leader_ ? handle_->force_n() : gripper_->force_n();
    g.fault_code = 0;
    std::vector<uint8_t> out(static_cast<size_t>(r.getEncodedSize()));
    r.encode(out.data(), 0, static_cast<int>(out.size()));
    if (sendto(arm_sock_.fd, out.data(), out.size(), 0, reinterpret_cast<const sockaddr *>(&to), sizeof to) < 0)
      ++send_errors_;
  }

  void publish_truth(int64_t now, const Vec6 &fhand) {
    d6lcm::sim_truth_t t;
    t.t_ns = now;
    t.sim_t_ns = world_.t_ns();
    t.side = side_;
    copy6(rig_.tcp_pose(), t.tcp_pose_m_rad);
    copy6(rig_.tcp_twist(), t.tcp_twist_mps_radps);
    copy6(fhand, t.hand_wrench_n_nm);
    copy6(leader_ ? Vec6::Zero() : rig_.contact_wrench(), t.contact_wrench_n_nm);
    t.gripper_position_m = leader_ ? handle_->position_m() : gripper_->position_m();
    t.gripper_force_n = leader_ ? handle_->force_n() : gripper_->force_n();
    t.hand_active = hand_active();
    t.hand_time_s = hand_t_s_;
    bus_.publish(prefix_ + "SIM_TRUTH", t);
  }

  std::string side_;
  bool leader_;
  World world_;
  Rig &rig_;
  rt::Bus bus_;
  std::string prefix_;
  rt::HealthPublisher health_;
  int32_t zero_[6] = {0, 0, 0, 0, 0, 0};
  int64_t link_timeout_ns_ = 100000000;
  // leader
  HandParams hp_;
  double start_delay_s_ = 1.0;
  std::optional<BilateralHand> hand_;
  int64_t hand_start_sim_ns_ = -1;
  double hand_t_s_ = 0.0;
  std::unique_ptr<HandleModel> handle_;
  // follower
  std::unique_ptr<ParallelGripper> gripper_;
  // I/O
  Fd arm_sock_, counts_sock_;
  sockaddr_in counts_to_{};
  uint64_t requests_ = 0, invalid_ = 0, late_ = 0, send_errors_ = 0;
  int64_t last_request_seq_ = 0, last_request_ns_ = 0, state_seq_ = 0;
};

}  // namespace

int world_main(int argc, char **argv) {
  CLI::App app{
      "d6sim world: one side of the bilateral set-up as a wall-clock-paced ODE world (f_physics, 1 kHz).\n"
      "Leader: Lite6-like arm, its Delta6, the operator's hand on the bilateral trajectory (starting\n"
      "hand.start_delay_s after the first arm command with seq > 0), the gripper handle. Follower:\n"
      "FR3-like arm, its Delta6, the plate bilateral.plate_depth_m below X^F_0, a parallel gripper.\n"
      "Sends the encoder counts to delta6-virtual (--counts), serves armd --driver sim on\n"
      "127.0.0.1:--arm-port, publishes sim_truth_t on <lcm.prefix>SIM_TRUTH every step.",
      "d6sim world"};
  rt::CommonOptions co;
  rt::add_common_options(app, co);
  std::string side, counts, params_file = D6SIM_DEFAULT_PARAMS;
  int arm_port = 0;
  app.add_option("--side", side, "leader or follower (world.side)")->check(CLI::IsMember({"leader", "follower"}));
  app.add_option("--arm-port", arm_port, "UDP port of the sim arm link on 127.0.0.1 (world.arm_port)")
      ->check(CLI::Range(1, 65535));
  app.add_option("--counts", counts, "udp:HOST:PORT of delta6-virtual's counts input (world.counts)");
  app.add_option("--params", params_file, "physics parameters (params.yaml; keys settable as --set sim.KEY=VALUE)")
      ->check(CLI::ExistingFile);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    return app.exit(e) == 0 ? rt::kExitOk : rt::kExitUsage;
  }
  rt::Config cfg(kWorldDefaults);
  Params p;
  try {
    // --set sim.KEY=VALUE goes to the physics parameters, every other key to the process config.
    rt::CommonOptions proc = co;
    proc.sets.clear();
    std::vector<std::string> sim_sets;
    for (const auto &s : co.sets) (s.rfind("sim.", 0) == 0 ? sim_sets : proc.sets).push_back(s);
    if (!side.empty()) proc.sets.push_back("world.side=" + side);
    if (arm_port != 0) proc.sets.push_back("world.arm_port=" + std::to_string(arm_port));
    if (!counts.empty()) proc.sets.push_back("world.counts=\"" + counts + "\"");
    rt::load_config(cfg, proc);
    p = Params::load_file(params_file);
    for (const auto &s : sim_sets) p.set(s.substr(4));
    validate_params(p);
    side = cfg.choice("world.side", {"leader", "follower"});
    if (co.print_config) {
      std::printf("%s\n", cfg.dump().c_str());
      return rt::kExitOk;
    }
    cfg.integer("world.arm_port", 1, 65535);
    if (!cfg.str("world.counts").empty()) parse_udp_target(cfg.str("world.counts"));
  } catch (const std::exception &e) {
    std::fprintf(stderr, "d6sim world: %s\n", e.what());
    return rt::kExitUsage;
  }
  rt::init_logging("world-" + side, co.log_level);
  rt::install_stop_handlers();
  try {
    SideWorld w(p, cfg, side);
    rt::RunReport rep("world-" + side);  // wall and CPU time from here (--stats)
    rt::apply_realtime(static_cast<int>(cfg.integer("world.rt_priority", 1, 99)), !co.no_realtime);
    rt::PeriodicLoop loop(w.dt_ns());
    // World time follows the wall clock: a tick that woke late (the machine is
    // shared) runs the steps it missed, at most kMaxCatchUp; beyond that the
    // world gives up the lag (counted, logged) rather than running in a burst.
    constexpr int64_t kMaxCatchUp = 20;
    const int64_t t0 = rt::now_ns();
    int64_t steps = 0;
    uint64_t resyncs = 0;
    while (!rt::stop_requested()) {
      loop.wait_next();
      if (rt::stop_requested()) break;
      const int64_t now = rt::now_ns();
      int64_t due = (now - t0) / w.dt_ns() - steps;
      if (due > kMaxCatchUp) {
        if (resyncs++ % 100 == 0)
          spdlog::warn("event=lag steps_behind={} resyncs={} (world time gives up the lag)", due, resyncs);
        steps += due - kMaxCatchUp;
        due = kMaxCatchUp;
      }
      for (int64_t i = 0; i < due; ++i, ++steps) w.tick(now);
      w.publish_health(now, loop, false);
    }
    w.publish_health(rt::now_ns(), loop, true, d6lcm::node_health_t::STATE_STOPPING);
    if (!co.stats_path.empty()) {
      rep.histogram("loop_jitter", loop.jitter());
      rep.value("deadline_misses", static_cast<double>(loop.deadline_misses()));
      rep.value("lag_resyncs", static_cast<double>(resyncs));
      rep.value("sim_t_s", w.sim_t_s());
      rep.value("arm_requests", static_cast<double>(w.requests()));
      rep.value("invalid", static_cast<double>(w.invalid()));
      if (!rep.write(co.stats_path)) {
        spdlog::error("event=failure reason=\"cannot write --stats {}: {}\"", co.stats_path, std::strerror(errno));
        return rt::kExitFailure;
      }
    }
    spdlog::info("event=stop signal={} sim_t_s={:.3f} requests={} invalid={} deadline_misses={} jitter_p99_us={:.1f}",
                 rt::stop_signal(), w.sim_t_s(), w.requests(), w.invalid(), loop.deadline_misses(),
                 1e-3 * static_cast<double>(loop.jitter().percentile_ns(0.99)));
  } catch (const ConfigError &e) {
    spdlog::error("event=config_error reason=\"{}\"", e.what());
    return rt::kExitUsage;
  } catch (const std::exception &e) {
    spdlog::error("event=failure reason=\"{}\"", e.what());
    return rt::kExitFailure;
  }
  return rt::kExitOk;
}

}  // namespace d6sim
