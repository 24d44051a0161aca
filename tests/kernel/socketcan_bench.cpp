// socketcan-bench: SocketCAN figures, run inside the guest by
// scripts/bench.d/60-socketcan (tests/kernel/run-in-guest), on vcan0 (FD).
//
//  1. Streams: delta6-virtual (the firmware's application) streams on
//     socketcan:IF in real time, set by SET_STREAM to the 1 kHz classic and
//     the 4 kHz FD stream (wrench + pose); the sensor client counts the
//     frames and samples it receives over the measured window and the
//     samples lost by sequence number.
//  2. Receive latency: a sender thread sends one classic sample (4 frames)
//     per millisecond on one socket; the sensor client reads them on another
//     socket. Latency = client's on_sample callback − the time just before
//     the sample's last frame was written (one clock, one process); also the
//     part up to the kernel's receive time stamp (Sample::t_ns).
//
// Prints `name: value unit (...)` lines. Under QEMU TCG every figure is
// slower than on a real CPU (see tests/kernel/README.md).
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "can/port.hpp"
#include "can/sensor_client.hpp"

extern char **environ;

namespace {

double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(p / 100.0 * (v.size() - 1) + 0.5));
  return v[i];
}

struct Child {
  pid_t pid = -1;
  int in = -1;
};

Child spawn_sensor(const std::string &bin, const std::string &uri, unsigned rate_hz) {
  Child c;
  int fds[2];
  if (pipe(fds) != 0) return c;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[0], 0);
  posix_spawn_file_actions_addclose(&fa, fds[1]);
  std::vector<std::string> args = {bin, "--can", uri, "--counts", "stdin", "--rate",
                                   std::to_string(rate_hz), "--quiet"};
  std::vector<char *> argv;
  for (auto &a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  if (posix_spawn(&c.pid, bin.c_str(), &fa, nullptr, argv.data(), environ) != 0) c.pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  close(fds[0]);
  c.in = fds[1];
  // The neutral pose, held: the sensor samples it at every tick.
  const char line[] = "0 0 0 0 0 0\n";
  if (write(c.in, line, sizeof line - 1) != static_cast<ssize_t>(sizeof line - 1)) {
    std::perror("socketcan-bench: write counts");
  }
  return c;
}

void stop_sensor(Child &c) {
  if (c.pid <= 0) return;
  kill(c.pid, SIGTERM);
  int st = 0;
  waitpid(c.pid, &st, 0);
  close(c.in);
  c.pid = -1;
}

/// One stream figure: SET_STREAM, 0.5 s to settle, then `seconds` measured.
bool stream(const std::string &bin, const std::string &uri, const char *name, unsigned rate_hz,
            d6_can_layout_t layout, double seconds) {
  auto port = d6::can::open_port(uri);
  d6::can::SensorClient client(*port, 0);
  Child c = spawn_sensor(bin, uri, rate_hz);
  if (c.pid <= 0) {
    std::printf("%s_frames_per_s: failed (cannot start %s)\n", name, bin.c_str());
    return false;
  }
  d6::can::CommandResult r;
  for (int i = 0; i < 20; ++i) {  // the sensor may still be starting
    r = client.set_stream(static_cast<uint16_t>(rate_hz),
                          D6_CAN_CONTENT_WRENCH | D6_CAN_CONTENT_POSE, layout, 500);
    if (r.ok()) break;
  }
  if (!r.ok()) {
    std::printf("%s_frames_per_s: failed (SET_STREAM: %s)\n", name, r.message().c_str());
    stop_sensor(c);
    return false;
  }
  const int64_t settle_end = d6::can::monotonic_ns() + 500000000LL;
  while (d6::can::monotonic_ns() < settle_end) client.poll(50);
  const auto s0 = client.stats();
  const int64_t t0 = d6::can::monotonic_ns();
  const int64_t t_end = t0 + static_cast<int64_t>(seconds * 1e9);
  while (d6::can::monotonic_ns() < t_end) client.poll(20);
  const double dt = static_cast<double>(d6::can::monotonic_ns() - t0) * 1e-9;
  const auto s1 = client.stats();
  stop_sensor(c);
  const uint64_t frames = s1.frames - s0.frames, samples = s1.samples - s0.samples;
  const uint64_t lost = s1.lost_samples - s0.lost_samples;
  const unsigned per_sample = layout == D6_CAN_LAYOUT_FD ? 1u : 4u;
  std::printf(
      "%s_frames_per_s: %.0f frames/s (%s %u Hz stream, %u frame(s)/sample + heartbeat: "
      "%llu frames, %llu samples = %.0f Hz in %.2f s; %llu samples lost; goal %u frames/s)\n",
      name, frames / dt, layout == D6_CAN_LAYOUT_FD ? "FD" : "classic", rate_hz, per_sample,
      static_cast<unsigned long long>(frames), static_cast<unsigned long long>(samples),
      samples / dt, dt, static_cast<unsigned long long>(lost), rate_hz * per_sample);
  std::printf("%s_lost_samples: %llu samples (of %llu in %.2f s)\n", name,
              static_cast<unsigned long long>(lost),
              static_cast<unsigned long long>(samples + lost), dt);
  return true;
}

void latency(const std::string &uri, int n) {
  auto tx = d6::can::open_port(uri);
  auto rx = d6::can::open_port(uri);
  d6::can::SensorClient client(*rx, 0);
  std::vector<std::atomic<int64_t>> t_send(256);
  std::vector<double> to_sample, to_stamp;
  client.on_sample([&](const d6::can::Sample &s) {
    const int64_t now = d6::can::monotonic_ns();
    const int64_t t = t_send[s.wire_seq & 0xFF].load();
    if (t == 0) return;
    to_sample.push_back(static_cast<double>(now - t) * 1e-3);
    to_stamp.push_back(static_cast<double>(s.t_ns - t) * 1e-3);
  });
  std::atomic<bool> done{false};
  std::thread sender([&] {
    d6_can_frame_t f[D6_CAN_MAX_FRAMES_PER_SAMPLE];
    d6_can_status_t st{};
    st.streaming = true;
    st.content = D6_CAN_CONTENT_WRENCH | D6_CAN_CONTENT_POSE;
    st.layout = D6_CAN_LAYOUT_CLASSIC;
    st.rate_hz = 1000;
    if (d6_can_pack_status(0, &st, &f[0]) == D6_CAN_OK) tx->send(f[0]);
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    for (int i = 0; i < n + 100; ++i) {  // the first 100: warm-up
      d6_can_sample_t s{};
      s.seq = static_cast<uint32_t>(i);
      s.force[0] = i;
      const size_t k = d6_can_pack_sample(0, &s, st.content, D6_CAN_LAYOUT_CLASSIC, f,
                                          D6_CAN_MAX_FRAMES_PER_SAMPLE);
      for (size_t j = 0; j + 1 < k; ++j) tx->send(f[j]);
      t_send[i & 0xFF].store(i < 100 ? 0 : d6::can::monotonic_ns());
      if (k > 0) tx->send(f[k - 1]);
      next.tv_nsec += 1000000;
      if (next.tv_nsec >= 1000000000) {
        next.tv_nsec -= 1000000000;
        ++next.tv_sec;
      }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    }
    done = true;
  });
  while (!done.load()) client.poll(20);
  client.poll(50);
  sender.join();
  std::printf("socketcan_rx_latency_p50_us: %.1f us (send of a classic sample's last frame -> "
              "sensor client's sample, %zu samples at 1 kHz, one process)\n",
              pct(to_sample, 50), to_sample.size());
  std::printf("socketcan_rx_latency_p99_us: %.1f us (of %zu; %llu lost)\n", pct(to_sample, 99),
              to_sample.size(), static_cast<unsigned long long>(client.stats().lost_samples));
  std::printf("socketcan_rx_kernel_stamp_p50_us: %.1f us (send -> the kernel's receive time "
              "stamp of that frame)\n",
              pct(to_stamp, 50));
}

}  // namespace

int main(int argc, char **argv) {
  std::string ifname = "vcan0", bin;
  double seconds = 3.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--if") == 0)
      ifname = argv[i + 1];
    else if (std::strcmp(argv[i], "--virtual") == 0)
      bin = argv[i + 1];
    else if (std::strcmp(argv[i], "--seconds") == 0)
      seconds = std::atof(argv[i + 1]);
  }
  if (bin.empty() || !(seconds > 0)) {
    std::fprintf(stderr,
                 "usage: socketcan-bench --virtual DELTA6_VIRTUAL [--if vcan0] [--seconds S]\n");
    return 2;
  }
  const std::string uri = "socketcan:" + ifname;
  try {
    if (!d6::can::open_port(uri)->fd_capable()) {
      std::fprintf(stderr, "socketcan-bench: %s is not CAN FD\n", ifname.c_str());
      return 1;
    }
    bool ok = stream(bin, uri, "socketcan_classic_1khz", 1000, D6_CAN_LAYOUT_CLASSIC, seconds);
    ok &= stream(bin, uri, "socketcan_fd_4khz", 4000, D6_CAN_LAYOUT_FD, seconds);
    latency(uri, 2000);
    return ok ? 0 : 1;
  } catch (const d6::can::PortError &e) {
    std::fprintf(stderr, "socketcan-bench: %s\n", e.what());
    return 1;
  }
}
