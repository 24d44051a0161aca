// d6sim world as a process, against the messages of its peers (this test is
// the sim driver of armd and delta6-virtual's counts input):
// - leader: the counts datagrams (six raw counts, the stored zero offsets at
//   rest), a state-only request answered with the echoed request_seq, garbage
//   and non-finite targets dropped and counted in HEALTH (the arm does not
//   move), the hand waiting until the first command with seq > 0 and starting
//   hand.start_delay_s later (SIM_TRUTH hand_active, hand_time_s), a target
//   followed; SIGINT: exit 0.
// - follower: a descent onto the plate gives a contact force on SIM_TRUTH and
//   changes the counts; the parallel gripper closes on the object up to the
//   commanded force limit (reply and truth); a stale request_seq is not applied;
//   --stats writes the run report at exit.
// Every wait is bounded; the world is stopped by its PID; the LCM URL and the
// UDP ports are this test's own.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "d6lcm/node_health_t.hpp"
#include "d6lcm/sim_arm_reply_t.hpp"
#include "d6lcm/sim_arm_request_t.hpp"
#include "d6lcm/sim_truth_t.hpp"
#include "runtime/bus.hpp"
#include "runtime/clock.hpp"
// CMocka last: its fail() macro clashes with the standard library headers.
#include "cmocka.hpp"

extern char **environ;

namespace {

std::string bin_dir() {
  const char *d = std::getenv("D6_BIN_DIR");
  return d ? d : "build/bin";
}

int g_port_base = 0;  // this test's UDP ports and LCM port (from the PID)

class World {
 public:
  explicit World(std::vector<std::string> opts) {
    std::vector<std::string> args = {bin_dir() + "/d6sim", "world", "--no-realtime", "--log-level", "warn"};
    args.insert(args.end(), opts.begin(), opts.end());
    std::vector<char *> argv;
    for (auto &a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, args[0].c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
      std::perror("posix_spawn d6sim");
      std::exit(1);
    }
  }
  ~World() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  /// SIGINT, then the exit code within timeout_s (-1: did not exit; it is killed).
  int interrupt(double timeout_s) {
    kill(pid_, SIGINT);
    const int64_t until = d6::rt::now_ns() + static_cast<int64_t>(timeout_s * 1e9);
    while (d6::rt::now_ns() < until) {
      int st = 0;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      }
      usleep(10000);
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
};

int udp_socket(int bind_port) {
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (bind_port > 0) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<uint16_t>(bind_port));
    if (bind(fd, reinterpret_cast<sockaddr *>(&a), sizeof a) != 0) {
      std::perror("bind");
      std::exit(1);
    }
  }
  return fd;
}

/// The sim driver's end of the arm link.
class ArmLink {
 public:
  explicit ArmLink(int port) : fd_(udp_socket(0)), port_(port) {}
  ~ArmLink() { close(fd_); }
  void send_raw(const void *d, size_t n) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<uint16_t>(port_));
    sendto(fd_, d, n, 0, reinterpret_cast<sockaddr *>(&a), sizeof a);
  }
  void send(const d6lcm::sim_arm_request_t &r) {
    std::vector<uint8_t> b(static_cast<size_t>(r.getEncodedSize()));
    r.encode(b.data(), 0, static_cast<int>(b.size()));
    send_raw(b.data(), b.size());
  }
  std::optional<d6lcm::sim_arm_reply_t> receive(int timeout_ms) {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, timeout_ms) <= 0) return std::nullopt;
    uint8_t buf[65536];
    const ssize_t n = recv(fd_, buf, sizeof buf, 0);
    d6lcm::sim_arm_reply_t r{};
    if (n <= 0 || r.decode(buf, 0, static_cast<int>(n)) != n) return std::nullopt;
    return r;
  }
  /// Sends and waits (bounded) for the reply with that request_seq.
  std::optional<d6lcm::sim_arm_reply_t> call(const d6lcm::sim_arm_request_t &r, int timeout_ms = 500) {
    send(r);
    const int64_t until = d6::rt::now_ns() + timeout_ms * 1000000LL;
    while (d6::rt::now_ns() < until) {
      auto rep = receive(50);
      if (rep && rep->request_seq == r.request_seq) return rep;
    }
    return std::nullopt;
  }

 private:
  int fd_;
  int port_;
};

d6lcm::sim_arm_request_t request(int64_t rseq, const double *pose, int64_t cmd_seq) {
  d6lcm::sim_arm_request_t r{};
  r.t_ns = d6::rt::now_ns();
  r.request_seq = rseq;
  r.has_target = pose != nullptr;
  if (pose) {
    std::memcpy(r.arm.flange_pose_target_m_rad, pose, sizeof r.arm.flange_pose_target_m_rad);
    r.arm.seq = cmd_seq;
    r.arm.t_ns = r.t_ns;
  }
  r.has_gripper = false;
  return r;
}

/// Latest counts datagram (bounded wait); false if none.
bool read_counts(int fd, int out[6], int timeout_ms) {
  bool got = false;
  const int64_t until = d6::rt::now_ns() + timeout_ms * 1000000LL;
  char buf[256];
  while (d6::rt::now_ns() < until) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, got ? 0 : 50) <= 0) {
      if (got) return true;
      continue;
    }
    const ssize_t n = recv(fd, buf, sizeof buf - 1, 0);
    if (n <= 0) continue;
    buf[n] = 0;
    std::istringstream ss(buf);
    int v[6];
    for (int i = 0; i < 6; ++i)
      if (!(ss >> v[i])) return false;
    std::string extra;
    if (ss >> extra) return false;
    std::memcpy(out, v, sizeof v);
    got = true;
  }
  return got;
}

struct Truth {
  std::optional<d6lcm::sim_truth_t> last;
  std::optional<d6lcm::node_health_t> health;
  uint64_t n = 0;
};

void pump(d6::rt::Bus &bus, int ms) {
  const int64_t until = d6::rt::now_ns() + ms * 1000000LL;
  while (d6::rt::now_ns() < until) bus.handle(10);
}

std::string url() { return "udpm://239.255.76.67:" + std::to_string(g_port_base + 10) + "?ttl=0"; }

void test_leader(void **) {
  const int arm_port = g_port_base, counts_port = g_port_base + 1;
  const int counts_fd = udp_socket(counts_port);
  d6::rt::Bus bus(url());
  Truth tr;
  bus.subscribe<d6lcm::sim_truth_t>("T.SIM_TRUTH", [&](const d6lcm::sim_truth_t &m, const d6::rt::RxMeta &) {
    tr.last = m;
    ++tr.n;
  });
  bus.subscribe<d6lcm::node_health_t>("T.HEALTH",
                                       [&](const d6lcm::node_health_t &m, const d6::rt::RxMeta &) { tr.health = m; });
  World w({"--side", "leader", "--arm-port", std::to_string(arm_port), "--counts",
           "udp:127.0.0.1:" + std::to_string(counts_port), "--lcm-url", url(), "--set", "lcm.prefix=T.", "--set",
           "world.zero_counts=[100, 200, 300, 400, 500, 16000]", "--set", "sim.hand.start_delay_s=0.3"});
  // Counts at rest: the stored zero offsets.
  int c[6];
  assert_true(read_counts(counts_fd, c, 3000));
  const int zero[6] = {100, 200, 300, 400, 500, 16000};
  for (int i = 0; i < 6; ++i) {
    assert_true(c[i] >= 0 && c[i] <= 16383);
    assert_true(std::abs(c[i] - zero[i]) <= 1);
  }
  ArmLink arm(arm_port);
  auto rep = arm.call(request(1, nullptr, 0));
  assert_true(rep.has_value());
  assert_int_equal(rep->arm.mode, d6lcm::arm_state_t::MODE_POSITION);
  double pose0[6];
  std::memcpy(pose0, rep->arm.flange_pose_m_rad, sizeof pose0);
  for (double v : pose0) assert_true(std::isfinite(v) && std::fabs(v) < 1e-9);
  // Garbage and a non-finite target: dropped, counted, nothing moves; the hand still waits.
  const char junk[] = "not an LCM message";
  arm.send_raw(junk, sizeof junk);
  double bad[6] = {0, 0, NAN, 0, 0, 0};
  rep = arm.call(request(2, bad, 0));
  assert_true(rep.has_value());
  for (double v : rep->arm.flange_pose_m_rad) assert_true(std::isfinite(v));
  pump(bus, 1300);
  assert_true(tr.last.has_value());
  assert_false(tr.last->hand_active);
  assert_string_equal(tr.last->side.c_str(), "leader");
  assert_true(tr.health.has_value());
  assert_true(tr.health->invalid >= 2);
  // Commands with seq > 0 at 250 Hz: the hand starts 0.3 s after the first one.
  int64_t first_cmd_ns = 0, active_ns = 0;
  double target[6];
  std::memcpy(target, pose0, sizeof target);
  for (int k = 0; k < 400 && active_ns == 0; ++k) {
    arm.send(request(10 + k, target, 1 + k));
    if (k == 0) first_cmd_ns = d6::rt::now_ns();
    (void)arm.receive(5);
    bus.handle(0);
    if (tr.last && tr.last->hand_active) active_ns = d6::rt::now_ns();
    usleep(4000);
  }
  assert_true(active_ns > 0);
  const double wait_s = 1e-9 * static_cast<double>(active_ns - first_cmd_ns);
  std::printf("hand started %.3f s after the first command (start delay 0.3 s)\n", wait_s);
  assert_true(wait_s > 0.25 && wait_s < 1.0);
  // A target 10 mm along x: the measured flange pose follows.
  target[0] += 0.01;
  double x = 0;
  for (int k = 0; k < 500; ++k) {
    auto r = arm.call(request(1000 + k, target, 1000 + k), 100);
    if (r) x = r->arm.flange_pose_m_rad[0];
    if (x > 0.009) break;
    usleep(4000);
  }
  assert_true(x > 0.009 && x < 0.011);
  pump(bus, 100);
  assert_true(tr.last->hand_time_s > 0.0);
  assert_int_equal(w.interrupt(5.0), 0);
  close(counts_fd);
}

void test_follower(void **) {
  const int arm_port = g_port_base + 2;
  d6::rt::Bus bus(url());
  Truth tr;
  bus.subscribe<d6lcm::sim_truth_t>("U.SIM_TRUTH", [&](const d6lcm::sim_truth_t &m, const d6::rt::RxMeta &) {
    tr.last = m;
    ++tr.n;
  });
  const std::string stats = "/tmp/d6-test-world-" + std::to_string(getpid()) + ".json";
  World w({"--side", "follower", "--arm-port", std::to_string(arm_port), "--lcm-url", url(), "--set", "lcm.prefix=U.",
           "--set", "sim.bilateral.plate_depth_m=0.02", "--stats", stats});
  ArmLink arm(arm_port);
  std::optional<d6lcm::sim_arm_reply_t> rep;
  for (int k = 0; k < 30 && !rep; ++k) rep = arm.call(request(1, nullptr, 0), 100);
  assert_true(rep.has_value());
  double target[6];
  std::memcpy(target, rep->arm.flange_pose_m_rad, sizeof target);
  // Down 30 mm in 1 mm steps: 10 mm into the plate (20 mm below the relaxed TCP).
  int64_t rs = 2, seq = 1;
  for (int k = 0; k < 30; ++k) {
    target[2] += 0.001;
    (void)arm.call(request(rs++, target, seq++), 100);
    usleep(4000);
  }
  for (int k = 0; k < 150; ++k) {
    (void)arm.call(request(rs++, target, seq++), 100);
    usleep(4000);
  }
  pump(bus, 100);
  assert_true(tr.last.has_value());
  assert_string_equal(tr.last->side.c_str(), "follower");
  const double fz = tr.last->contact_wrench_n_nm[2];
  std::printf("plate force on the follower TCP: %.2f N (z)\n", fz);
  assert_true(fz < -1.0);  // the plate pushes back against the descent
  // A stale request_seq is answered but not applied.
  double up[6];
  std::memcpy(up, target, sizeof up);
  up[2] -= 0.02;
  rep = arm.call(request(rs - 5, up, seq++), 200);
  assert_true(rep.has_value());
  usleep(200000);
  rep = arm.call(request(rs++, nullptr, 0), 200);
  assert_true(rep.has_value());
  assert_true(std::fabs(rep->arm.flange_pose_m_rad[2] - target[2]) < 1e-3);
  // The gripper closes on the 30 mm object; the force limit (8 N) stops it.
  d6lcm::sim_arm_request_t g = request(rs++, nullptr, 0);
  g.has_gripper = true;
  g.gripper.mode = d6lcm::gripper_command_t::MODE_POSITION;
  g.gripper.position_target_m = 0.0;
  g.gripper.force_limit_n = 8.0;
  (void)arm.call(g, 200);
  usleep(1200000);  // 80 mm at 0.1 m/s
  rep = arm.call(request(rs++, nullptr, 0), 200);
  assert_true(rep.has_value());
  std::printf("gripper: opening %.4f m, grip force %.2f N\n", rep->gripper.position_m, rep->gripper.force_n);
  assert_true(std::fabs(rep->gripper.force_n - 8.0) < 0.05);
  assert_true(std::fabs(rep->gripper.position_m - (0.03 - 8.0 / 2000)) < 1e-4);
  assert_int_equal(w.interrupt(5.0), 0);
  // --stats: the run report with the loop's jitter and the link's requests.
  FILE *f = std::fopen(stats.c_str(), "r");
  assert_non_null(f);
  char buf[4096];
  const size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  buf[n] = 0;
  std::fclose(f);
  std::remove(stats.c_str());
  assert_non_null(std::strstr(buf, "\"loop_jitter\""));
  assert_non_null(std::strstr(buf, "\"arm_requests\""));
  assert_non_null(std::strstr(buf, "\"node\": \"world-follower\""));
}

}  // namespace

int main() {
  g_port_base = 21000 + static_cast<int>(getpid() % 2000) * 20;
  try {
    d6::rt::Bus probe(url());
  } catch (const std::exception &e) {
    std::printf("skipped: LCM udpm on loopback unavailable: %s\n", e.what());
    return 77;
  }
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_leader),
      cmocka_unit_test(test_follower),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
