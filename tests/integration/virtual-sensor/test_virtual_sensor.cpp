// End to end: delta6-virtual (the firmware's application, POSIX port) fed
// with known encoder counts on stdin → CAN frames on the UDP loopback bus →
// the host sensor client (host/can) → pose and wrench compared with the
// double model (common/delta6) within the wire quantisation plus the
// fixed-point budget, the sequence unbroken. Then corrupted encoder frames
// (mismatched inverse, diagnostic, disconnected) → the sample arrives with
// D6_CAN_ST_ENC_FAULT and carries no wrench computed from it. Also: ZERO at
// the neutral pose is stored in the flash file and survives a restart; QUERY
// reports the stored record's CRC. Last, real time: counts as UDP datagrams at
// a 200 Hz stream rate, the 10 Hz heartbeat, and a clean exit on SIGTERM.
// Between two sensor processes the test reads what the exited one left unread
// (drain), and a process counts as up at its own first sample (counter 0).
//
// Exit 77 (skipped) when the UDP bus cannot be opened here (no multicast
// route on loopback: scripts/setup adds it). With a CAN URI as its argument
// it runs on that bus instead (tests/kernel: socketcan:vcan0 in a guest).
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "can/d6_can_phys.h"
#include "can/port.hpp"
#include "can/sensor_client.hpp"
#include "d6cfg/d6cfg.h"
#include "delta6/delta6.h"

extern char **environ;

namespace {

int failures = 0;
#define CHECK(cond)                                                        \
  do {                                                                     \
    if (!(cond)) {                                                         \
      std::fprintf(stderr, "FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                          \
    }                                                                      \
  } while (0)

uint32_t rng_state = 0x5EED1234u;
uint32_t rnd() {
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 17;
  rng_state ^= rng_state << 5;
  return rng_state;
}

/// delta6-virtual as a child process, counts written to its stdin.
class VirtualSensor {
 public:
  VirtualSensor(const std::string &bin, const std::string &can, const std::string &flash)
      : VirtualSensor(bin, {"--can", can, "--counts", "stdin", "--fast", "--flash", flash}) {}
  VirtualSensor(const std::string &bin, std::vector<std::string> opts) {
    int fds[2];
    if (pipe(fds) != 0) std::abort();
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[0], 0);
    posix_spawn_file_actions_addclose(&fa, fds[1]);
    std::vector<std::string> args = {bin};
    args.insert(args.end(), opts.begin(), opts.end());
    std::vector<char *> argv;
    for (auto &a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, bin.c_str(), &fa, nullptr, argv.data(), environ) != 0) {
      std::perror("posix_spawn delta6-virtual");
      std::exit(1);
    }
    posix_spawn_file_actions_destroy(&fa);
    rd_ = fds[0];  // kept: the child's stdin shares its file status flags
    in_ = fds[1];
  }
  ~VirtualSensor() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      (void)finish();
    }
    if (rd_ >= 0) close(rd_);
  }
  /// Sends SIGTERM and returns the exit status.
  int terminate() {
    kill(pid_, SIGTERM);
    return finish();
  }
  /// True if the child's stdin (the pipe's read end) is set O_NONBLOCK now.
  bool stdin_nonblocking() const { return (fcntl(rd_, F_GETFL) & O_NONBLOCK) != 0; }
  void line(const std::string &l) {
    const std::string s = l + "\n";
    if (write(in_, s.data(), s.size()) != static_cast<ssize_t>(s.size())) std::perror("write");
  }
  /// Closes stdin (end of input) and returns the exit status.
  int finish() {
    if (in_ >= 0) close(in_);
    in_ = -1;
    int st = 0;
    if (pid_ > 0 && waitpid(pid_, &st, 0) == pid_) {
      pid_ = -1;
      return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
  int in_ = -1;
  int rd_ = -1;
};

std::string counts_line(const std::array<uint16_t, 6> &raw) {
  std::string s;
  for (auto r : raw) s += std::to_string(r) + " ";
  return s;
}

/// Waits for the sample with unwrapped sequence number `seq`.
std::optional<d6::can::Sample> wait_sample(d6::can::SensorClient &c, uint64_t seq,
                                           std::optional<d6::can::Sample> &last) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (std::chrono::steady_clock::now() < deadline) {
    if (last && last->seq == seq) return last;
    if (c.poll(1) < 0) return std::nullopt;
  }
  if (last && last->seq == seq) return last;
  return std::nullopt;
}

/// Waits for the next delivered sample (after `last` was reset).
std::optional<d6::can::Sample> wait_any(d6::can::SensorClient &c,
                                        std::optional<d6::can::Sample> &last) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (!last && std::chrono::steady_clock::now() < deadline) {
    if (c.poll(1) < 0) break;
  }
  return last;
}

bool near(double a, double b, double tol) {
  return std::fabs(a - b) <= tol;
}

}  // namespace

int main(int argc, char **argv) {
  const char *bin_dir = std::getenv("D6_BIN_DIR");
  const std::string bin = std::string(bin_dir ? bin_dir : "build/bin") + "/delta6-virtual";
  if (access(bin.c_str(), X_OK) != 0) {
    std::fprintf(stderr, "FAIL: %s not found\n", bin.c_str());
    return 1;
  }
  // A bus of our own: group and port from the pid, so parallel runs don't meet.
  // Or the bus given as the argument (tests/kernel: socketcan:vcan0 in a guest).
  const int pid = static_cast<int>(getpid());
  const std::string can = argc > 1 ? std::string(argv[1])
                                   : "udp:239.255." + std::to_string(10 + pid % 200) + "." +
                                         std::to_string(1 + (pid / 200) % 250) + ":" +
                                         std::to_string(20000 + pid % 20000);
  std::unique_ptr<d6::can::Port> port;
  try {
    port = d6::can::open_port(can);
  } catch (const std::exception &e) {
    if (argc > 1) {
      std::fprintf(stderr, "FAIL: cannot open %s: %s\n", can.c_str(), e.what());
      return 1;
    }
    std::printf("SKIP: cannot open the UDP CAN bus %s: %s\n", can.c_str(), e.what());
    return 77;
  }
  char dir_tmpl[] = "/tmp/d6-virtual-XXXXXX";
  if (mkdtemp(dir_tmpl) == nullptr) return 1;
  const std::string flash = std::string(dir_tmpl) + "/flash.bin";

  d6::can::SensorClient client(*port, 0);
  std::optional<d6::can::Sample> last;
  uint64_t delivered = 0;
  client.on_sample([&](const d6::can::Sample &s) {
    last = s;
    ++delivered;
  });

  // Between two sensor processes: read what the one that exited left unread.
  // The test stops reading once it has the sample it waits for, so frames of
  // the old process (samples fed after it, heartbeats) can still wait in the
  // client's socket; read as the new process's, they answer "is it up?"
  // before it has opened its CAN port (a command sent then is lost: no ACK)
  // and give its first sample the old process's values. On the udp: bus each
  // process is a sender of its own; SocketCAN names no sender, so only the
  // order tells them apart: everything the old process sent is read here,
  // until the bus has been quiet for longer than kQuietRestartNs (so that the
  // client takes the next counter 0 for a restart even without the boot
  // heartbeat).
  const auto drain = [&] {
    const int quiet_ms = static_cast<int>(d6::can::SensorClient::kQuietRestartNs / 1000000) + 10;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (client.poll(quiet_ms) > 0 && std::chrono::steady_clock::now() < deadline) {
    }
    client.flush();
    last.reset();
  };
  // The first sample of a process just started: its own (counter at 0), which
  // also says that it listens to commands now.
  const auto first_sample = [&](VirtualSensor &vs, const std::string &line) {
    vs.line(line);
    auto s = wait_any(client, last);
    CHECK(s.has_value());
    if (s) CHECK(s->wire_seq == 0u);
    return s;
  };

  d6_params_t p;
  d6_params_default(&p);
  std::array<uint16_t, 6> zero{};
  for (auto &z : zero) z = static_cast<uint16_t>(rnd() & 0x3FFF);

  uint64_t seq = 0;
  {
    VirtualSensor vs(bin, can, flash);
    // 1. Neutral pose, then ZERO: the sensor stores the offsets; then raw counts on.
    vs.line(counts_line(zero));
    auto s0 = wait_sample(client, seq, last);
    CHECK(s0.has_value());
    if (!s0) {
      std::fprintf(stderr, "FAIL: no sample from delta6-virtual on %s\n", can.c_str());
      return 1;
    }
    CHECK(s0->status & D6_CAN_ST_NOT_ZEROED);
    std::thread feeder([&] {  // commands are answered at the next tick
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
      vs.line(counts_line(zero));
    });
    const auto zr = client.zero(1000);
    feeder.join();
    CHECK(zr.ok());
    ++seq;
    CHECK(wait_sample(client, seq, last).has_value());
    // Raw counts too (classic frames; 500 Hz keeps the bus load under 80 %).
    std::thread feeder1([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
      vs.line(counts_line(zero));
    });
    const auto sr = client.set_stream(500, D6_CAN_CONTENT_ALL, D6_CAN_LAYOUT_CLASSIC, 1000);
    feeder1.join();
    CHECK(sr.ok());
    CHECK(sr.detail == 500);
    ++seq;
    CHECK(wait_sample(client, seq, last).has_value());

    // 2. Known deflections: pose and wrench against the double model.
    std::optional<d6::can::Sample> prev;
    int compared = 0;
    for (int k = 0; k < 200; ++k) {
      std::array<uint16_t, 6> raw{};
      int32_t delta[6];
      for (int i = 0; i < 6; ++i) {
        delta[i] = static_cast<int32_t>(rnd() % 301) - 150;
        raw[i] = static_cast<uint16_t>((zero[i] + delta[i] + 16384) % 16384);
      }
      vs.line(counts_line(raw));
      ++seq;
      auto s = wait_sample(client, seq, last);
      CHECK(s.has_value());
      if (!s) break;
      CHECK(s->complete);
      CHECK(s->raw == raw);
      double th[6], w[6], x[6];
      d6_theta_from_counts(&p, delta, th);
      CHECK(d6_wrench(&p, th, w, x) == D6_OK);
      if (s->status & D6_CAN_ST_SATURATED) continue;
      CHECK(s->status == 0);
      CHECK(s->valid);
      for (int i = 0; i < 3; ++i) {
        CHECK(near(s->pose[i], x[i], 0.5 * D6_CAN_POSITION_M_PER_LSB + 5e-6));
        CHECK(near(s->pose[3 + i], x[3 + i], 0.5 * D6_CAN_ORIENTATION_RAD_PER_LSB + 1e-4));
        CHECK(near(s->wrench[i], w[i], 0.5 * D6_CAN_FORCE_N_PER_LSB + 0.02));
        CHECK(near(s->wrench[3 + i], w[3 + i], 0.5 * D6_CAN_MOMENT_NM_PER_LSB + 0.5e-3));
      }
      ++compared;
      prev = s;
    }
    CHECK(compared >= 150);

    // 3. Corrupted encoder frames: flagged, no wrench from them, sequence goes on.
    const char *faults[] = {"M", "S", "D", "F100", "B"};
    for (int f = 0; f < 5 && prev; ++f) {
      std::array<uint16_t, 6> raw = zero;
      raw[0] = static_cast<uint16_t>((zero[0] + 100) % 16384);  // would move the pose
      std::string l;
      for (int i = 0; i < 6; ++i)
        l += (i == f ? std::string(faults[f]) : std::to_string(raw[i])) + " ";
      vs.line(l);
      ++seq;
      auto s = wait_sample(client, seq, last);
      CHECK(s.has_value());
      if (!s) break;
      CHECK(s->status & D6_CAN_ST_ENC_FAULT);
      CHECK(!s->valid);  // the client publishes no wrench/pose of its own for it
      CHECK(s->raw_err == (1u << f));
      CHECK(s->wrench == prev->wrench);  // held: nothing computed from the bad sample
      CHECK(s->pose == prev->pose);
    }
    // 4. A good sample again.
    vs.line(counts_line(zero));
    ++seq;
    auto s = wait_sample(client, seq, last);
    CHECK(s.has_value() && s->status == 0 && s->valid);
    if (s) {
      for (int i = 0; i < 6; ++i) CHECK(std::fabs(s->wrench[i]) < 1e-3);
    }
    CHECK(client.stats().lost_samples == 0);
    CHECK(client.stats().incomplete_samples == 0);
    CHECK(client.stats().malformed == 0);

    // 5. QUERY: the stored record's CRC.
    // The command is answered in a tick (one input line): the feeder's sample
    // may reach the client before or after the reply, so wait for it
    // explicitly before counting deliveries again.
    const auto settle = [&](uint64_t since) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
      while (delivered == since && std::chrono::steady_clock::now() < deadline) client.poll(1);
      CHECK(delivered == since + 1);
    };
    const uint64_t before_query = delivered;
    std::thread feeder2([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
      vs.line(counts_line(zero));
    });
    const auto q = client.query(1000);
    feeder2.join();
    CHECK(q.ok());
    // The firmware speaks this host's protocol version (INFO after the ACK).
    CHECK(client.heartbeat().info.protocol == D6_CAN_PROTOCOL_VERSION);
    CHECK(!client.protocol_mismatch());
    CHECK(client.stats().protocol_mismatch_samples == 0);
    settle(before_query);
    uint8_t img[D6CFG_IMAGE_BYTES];
    FILE *fp = std::fopen(flash.c_str(), "rb");
    CHECK(fp != nullptr);
    if (fp) {
      CHECK(std::fread(img, 1, sizeof img, fp) == sizeof img);
      std::fclose(fp);
      d6cfg_t cfg;
      CHECK(d6cfg_decode(img, sizeof img, &cfg) == D6CFG_OK);
      for (int i = 0; i < 6; ++i) CHECK(cfg.zero_counts[i] == zero[i]);
      CHECK(cfg.zeroed == 1);
      CHECK(q.detail == d6cfg_record_crc(&cfg));
      CHECK(q.detail == (img[36] | img[37] << 8 | img[38] << 16 | static_cast<uint32_t>(img[39]) << 24));
    }
    // 5b. CAN FD layout (FD_SAMPLE + FD_RAW with bit-rate switching), same checks.
    const uint64_t before_stream = delivered;
    std::thread feeder3([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
      vs.line(counts_line(zero));
    });
    const auto fr = client.set_stream(1000, D6_CAN_CONTENT_ALL, D6_CAN_LAYOUT_FD, 1000);
    feeder3.join();
    CHECK(fr.ok());
    settle(before_stream);
    last.reset();
    for (int k = 0; k < 40; ++k) {
      std::array<uint16_t, 6> raw{};
      int32_t delta[6];
      for (int i = 0; i < 6; ++i) {
        delta[i] = static_cast<int32_t>(rnd() % 301) - 150;
        raw[i] = static_cast<uint16_t>((zero[i] + delta[i] + 16384) % 16384);
      }
      if (k == 20) {  // one corrupted frame in FD too
        vs.line("D " + std::to_string(raw[1]) + " " + std::to_string(raw[2]) + " " +
                std::to_string(raw[3]) + " " + std::to_string(raw[4]) + " " +
                std::to_string(raw[5]));
        const uint64_t before = delivered;
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
        while (delivered == before && std::chrono::steady_clock::now() < deadline) client.poll(1);
        CHECK(last && last->layout == D6_CAN_LAYOUT_FD && (last->status & D6_CAN_ST_ENC_FAULT));
        CHECK(last && last->raw_err == 1u && !last->valid);
        continue;
      }
      vs.line(counts_line(raw));
      const uint64_t before = delivered;
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
      while (delivered == before && std::chrono::steady_clock::now() < deadline) client.poll(1);
      CHECK(delivered == before + 1);
      if (!last) break;
      CHECK(last->layout == D6_CAN_LAYOUT_FD);
      CHECK(last->complete);
      CHECK(last->raw == raw);
      double th[6], w[6], x[6];
      d6_theta_from_counts(&p, delta, th);
      CHECK(d6_wrench(&p, th, w, x) == D6_OK);
      if (last->status & D6_CAN_ST_SATURATED) continue;
      CHECK(last->status == 0);
      for (int i = 0; i < 3; ++i) {
        CHECK(near(last->pose[i], x[i], 0.5 * D6_CAN_POSITION_M_PER_LSB + 5e-6));
        CHECK(near(last->pose[3 + i], x[3 + i], 0.5 * D6_CAN_ORIENTATION_RAD_PER_LSB + 1e-4));
        CHECK(near(last->wrench[i], w[i], 0.5 * D6_CAN_FORCE_N_PER_LSB + 0.02));
        CHECK(near(last->wrench[3 + i], w[3 + i], 0.5 * D6_CAN_MOMENT_NM_PER_LSB + 0.5e-3));
      }
    }
    CHECK(client.stats().lost_samples == 0);
    // 5c. REBOOT: ACK, then the application restarts from the stored record
    //     (classic wrench + pose, zeroed), its sample counter from 0.
    std::thread feeder4([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
      vs.line(counts_line(zero));
    });
    const auto rb = client.reboot(1000);
    feeder4.join();
    CHECK(rb.ok());
    last.reset();
    vs.line(counts_line(zero));
    vs.line(counts_line(zero));
    const auto s_rb = wait_any(client, last);
    CHECK(s_rb.has_value());
    if (s_rb) {
      CHECK(s_rb->layout == D6_CAN_LAYOUT_CLASSIC);
      CHECK(s_rb->wire_seq <= 1u);
      CHECK(s_rb->status == 0);  // zero offsets came back from the flash file
    }
    // Samples the client does not read before the process exits: the next
    // section's start must not take them for the new process's (drain).
    for (int k = 0; k < 3; ++k) vs.line(counts_line(zero));
    CHECK(vs.finish() == 0);  // end of input: clean exit
  }
  // 6. Restart from the flash file: zeroed at once, neutral reads zero wrench.
  {
    drain();
    VirtualSensor vs(bin, can, flash);
    auto s = first_sample(vs, counts_line(zero));
    if (s) {
      CHECK(s->status == 0);
      CHECK(near(s->pose[2], 0.167301, 2e-6));
    }
    // 6b. SAVE: the stream settings in effect become the stored boot values
    //     (the flash file), and a restart streams with them.
    auto with_tick = [&](auto fn) {  // the stdin sensor answers on a tick: feed ticks until it has
      std::atomic<bool> done{false};
      std::thread feeder([&] {
        for (int i = 0; i < 100 && !done; ++i) {  // bounded: 3 s
          std::this_thread::sleep_for(std::chrono::milliseconds(30));
          if (!done) vs.line(counts_line(zero));
        }
      });
      const auto r = fn();
      done = true;
      feeder.join();
      return r;
    };
    const auto ss = with_tick([&] { return client.set_stream(300, D6_CAN_CONTENT_ALL, D6_CAN_LAYOUT_FD, 1000); });
    CHECK(ss.ok());
    d6_can_command_t save{};
    save.opcode = D6_CAN_OP_SAVE;
    const auto sv = with_tick([&] { return client.command(save, 1000); });
    CHECK(sv.ok());
    {
      uint8_t img[D6CFG_IMAGE_BYTES];
      FILE *fp = std::fopen(flash.c_str(), "rb");
      CHECK(fp != nullptr);
      d6cfg_t rec{};
      if (fp) {
        CHECK(std::fread(img, 1, sizeof img, fp) == sizeof img);
        std::fclose(fp);
        CHECK(d6cfg_decode(img, sizeof img, &rec) == D6CFG_OK);
      }
      CHECK(rec.rate_hz == 300 && rec.stream_mask == D6_CAN_CONTENT_ALL && rec.can_fd == 1 && rec.zeroed == 1);
      CHECK(sv.detail == d6cfg_record_crc(&rec));  // SAVE's ACK names the stored record
    }
    CHECK(vs.finish() == 0);
  }
  // 6c. Restart after SAVE: the saved stream (FD, all content, 300 Hz) from the first sample.
  {
    drain();
    VirtualSensor vs(bin, can, flash);
    auto s = first_sample(vs, counts_line(zero));
    if (s) {
      CHECK(s->layout == D6_CAN_LAYOUT_FD);
      CHECK(s->parts == D6_CAN_CONTENT_ALL);
    }
    std::atomic<bool> queried{false};
    std::thread feeder([&] {
      for (int i = 0; i < 100 && !queried; ++i) {  // bounded: 3 s
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
        if (!queried) vs.line(counts_line(zero));
      }
    });
    const auto q = client.query(1000);
    queried = true;
    feeder.join();
    CHECK(q.ok() && client.heartbeat().status.rate_hz == 300);
    CHECK(vs.finish() == 0);
  }
  // 7. Real time: counts as UDP datagrams, 200 Hz stream, 10 Hz heartbeat,
  //    SIGTERM ends it cleanly.
  {
    drain();  // before the free port is picked: the sensor binds it right after
    int probe = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t alen = sizeof a;
    CHECK(bind(probe, reinterpret_cast<sockaddr *>(&a), sizeof a) == 0);
    CHECK(getsockname(probe, reinterpret_cast<sockaddr *>(&a), &alen) == 0);
    close(probe);  // the sensor binds this free port next
    const int counts_port = ntohs(a.sin_port);
    const std::string flash2 = std::string(dir_tmpl) + "/flash2.bin";
    VirtualSensor vs(bin, {"--can", can, "--counts", "udp:127.0.0.1:" + std::to_string(counts_port),
                           "--rate", "200", "--flash", flash2, "--quiet"});
    int tx = socket(AF_INET, SOCK_DGRAM, 0);
    const std::string dgram = counts_line(zero);
    last.reset();
    const uint64_t hb0 = client.stats().heartbeats, lost0 = client.stats().lost_samples;
    uint64_t first = 0, n = 0;
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(1200)) {
      (void)sendto(tx, dgram.data(), dgram.size(), 0, reinterpret_cast<sockaddr *>(&a), sizeof a);
      const uint64_t before = delivered;
      client.poll(5);
      if (n == 0 && delivered != before) first = last->seq - (delivered - before - 1);
      if (before != delivered) n += delivered - before;
    }
    close(tx);
    const uint64_t span = last ? last->seq - first + 1 : 0;
    const uint64_t hbs = client.stats().heartbeats - hb0;
    std::printf("real time: %llu samples (seq span %llu) and %llu heartbeats in 1.2 s\n",
                static_cast<unsigned long long>(n), static_cast<unsigned long long>(span),
                static_cast<unsigned long long>(hbs));
    CHECK(n >= 120 && n <= 290);  // 200 Hz × 1.2 s, minus start-up, with slack for load
    CHECK(span == n);             // unbroken
    CHECK(client.stats().lost_samples == lost0);
    CHECK(hbs >= 6 && hbs <= 16);
    const auto tk = std::chrono::steady_clock::now();
    CHECK(vs.terminate() == 0);
    CHECK(std::chrono::steady_clock::now() - tk < std::chrono::seconds(1));
    std::remove(flash2.c_str());
  }
  // 8. Line framing: a line over 511 bytes whose tail is a sample, and a
  //    sample followed by a NUL byte, are one input error each, whole; the
  //    next line is the first sample. At exit stdin's O_NONBLOCK is undone.
  {
    drain();  // section 7's process streamed until SIGTERM, unzeroed (flash2)
    VirtualSensor vs(bin, can, flash);
    std::array<uint16_t, 6> moved = zero;
    moved[0] = static_cast<uint16_t>((zero[0] + 300) % 16384);
    vs.line(std::string(3000, ' ') + counts_line(moved));
    vs.line(std::string(600, ' ') + counts_line(moved));
    std::string with_nul = counts_line(moved);
    with_nul += '\0';
    with_nul += " 1";
    vs.line(with_nul);
    const auto s = first_sample(vs, counts_line(zero));
    if (s) {
      CHECK(s->valid);
      for (int i = 0; i < 6; ++i) CHECK(std::fabs(s->wrench[i]) < 1e-3);  // the zero line, not `moved`
    }
    CHECK(vs.finish() == 0);
    CHECK(!vs.stdin_nonblocking());
  }
  std::remove(flash.c_str());
  rmdir(dir_tmpl);
  std::printf("virtual sensor end to end: %d samples, %d failure(s)\n", static_cast<int>(seq) + 1,
              failures);
  return failures == 0 ? 0 : 1;
}
