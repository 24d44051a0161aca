#pragma once
// Helpers of the daemon tests (CMocka from C++): a child process started by
// PID (optional stdin pipe, output to a log file), bounded waits, private
// buses (an LCM URL and a udp: CAN bus of the test's own, from its pid).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "runtime/bus.hpp"
#include "runtime/clock.hpp"

extern char **environ;

namespace dt {

inline std::string bin(const std::string &name) {
  const char *d = std::getenv("D6_BIN_DIR");
  return std::string(d ? d : "build/bin") + "/" + name;
}

/// A private LCM URL and udp: CAN bus (salt: several per test).
inline std::string lcm_url(int salt = 0) {
  const int pid = static_cast<int>(getpid());
  // A block of 20 ports, aligned as the launch tests' blocks are, so that
  // this bus's lanes (its port + 0..8, host/runtime/bus.hpp) never overlap
  // another test's ports only in part.
  return "udpm://239.255.76." + std::to_string(100 + (pid + salt) % 150) + ":" +
         std::to_string(30000 + (pid * 7 + salt) % 1500 * 20) + "?ttl=0";
}
inline std::string can_bus(int salt = 0) {
  const int pid = static_cast<int>(getpid());
  return "udp:239.255." + std::to_string(30 + (pid + salt) % 200) + "." + std::to_string(1 + (pid / 200) % 250) +
         ":" + std::to_string(10000 + (pid * 3 + salt) % 20000);
}

class Child {
 public:
  /// Starts argv[0] with argv; stdin from a pipe when with_stdin; stdout+stderr to log.
  Child(const std::vector<std::string> &argv, const std::string &log, bool with_stdin = false) : log_(log) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    int fds[2] = {-1, -1};
    if (with_stdin) {
      if (pipe(fds) != 0) std::abort();
      posix_spawn_file_actions_adddup2(&fa, fds[0], 0);
      posix_spawn_file_actions_addclose(&fa, fds[1]);
    } else {
      posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    }
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    std::vector<std::string> a = argv;
    std::vector<char *> av;
    for (auto &s : a) av.push_back(s.data());
    av.push_back(nullptr);
    if (posix_spawn(&pid_, a[0].c_str(), &fa, nullptr, av.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
    if (with_stdin) {
      close(fds[0]);
      in_ = fds[1];
      fcntl(in_, F_SETFD, FD_CLOEXEC);
    }
  }
  ~Child() {
    if (in_ >= 0) close(in_);
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  Child(const Child &) = delete;
  Child &operator=(const Child &) = delete;
  pid_t pid() const { return pid_; }
  bool line(const std::string &l) {
    const std::string s = l + "\n";
    return in_ >= 0 && write(in_, s.data(), s.size()) == static_cast<ssize_t>(s.size());
  }
  /// Sends sig and waits up to timeout_ms; exit code, 128+signal, or -1 when still running (then SIGKILLed).
  int stop(int sig = SIGTERM, int timeout_ms = 3000) {
    if (pid_ <= 0) return -1;
    kill(pid_, sig);
    return wait(timeout_ms);
  }
  int wait(int timeout_ms) {
    if (pid_ <= 0) return -1;
    int st = 0;
    for (int waited = 0; waited <= timeout_ms; waited += 5) {
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
    return -1;
  }
  bool running() {
    return pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0;
  }
  const std::string &log() const { return log_; }

 private:
  pid_t pid_ = -1;
  int in_ = -1;
  std::string log_;
};

/// Dispatches the bus until pred() or timeout_ms.
inline bool wait_for(d6::rt::Bus &bus, int timeout_ms, const std::function<bool()> &pred) {
  const int64_t end = d6::rt::now_ns() + static_cast<int64_t>(timeout_ms) * 1000000LL;
  while (d6::rt::now_ns() < end) {
    if (pred()) return true;
    bus.handle(5);
  }
  return pred();
}

inline void dump_log(const std::string &path) {
  std::FILE *f = std::fopen(path.c_str(), "r");
  if (!f) return;
  std::fprintf(stderr, "---- %s\n", path.c_str());
  char buf[512];
  while (std::fgets(buf, sizeof buf, f)) std::fputs(buf, stderr);
  std::fclose(f);
}

inline std::string tmpdir() {
  char t[] = "/tmp/d6-daemons-XXXXXX";
  return mkdtemp(t) ? std::string(t) : std::string("/tmp");
}

}  // namespace dt
