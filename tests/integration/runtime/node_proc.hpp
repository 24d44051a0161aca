#pragma once
// Helpers of the node process tests: a private LCM URL, spawning a process
// and stopping it by PID with bounded waits, and pumping a bus for a while.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "runtime/bus.hpp"
#include "runtime/clock.hpp"

namespace nodetest {

/// udpm on loopback with a port of this test process's own (no other test hears it).
inline std::string private_url(int salt) {
  const int port = 20000 + static_cast<int>((getpid() * 7 + salt) % 20000);
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

struct Proc {
  pid_t pid = -1;
  int status = 0;
  bool exited = false;

  bool start(const std::vector<std::string> &argv, const std::string &log_path) {
    pid = fork();
    if (pid < 0) return false;
    if (pid == 0) {
      FILE *f = std::freopen(log_path.c_str(), "w", stderr);
      (void)f;
      std::vector<char *> a;
      for (const auto &s : argv) a.push_back(const_cast<char *>(s.c_str()));
      a.push_back(nullptr);
      execv(a[0], a.data());
      _exit(127);
    }
    return true;
  }
  /// Waits up to timeout_ms for the process to exit; true when it did.
  bool wait_exit(int timeout_ms) {
    if (exited) return true;
    const int64_t end = d6::rt::now_ns() + static_cast<int64_t>(timeout_ms) * 1000000;
    while (d6::rt::now_ns() < end) {
      const pid_t r = waitpid(pid, &status, WNOHANG);
      if (r == pid) {
        exited = true;
        return true;
      }
      usleep(5000);
    }
    return false;
  }
  /// SIGTERM, then SIGKILL after timeout_ms; returns the exit code (or 128+signal).
  int stop(int timeout_ms = 3000) {
    if (pid <= 0) return -1;
    if (!exited) kill(pid, SIGTERM);
    if (!wait_exit(timeout_ms)) {
      kill(pid, SIGKILL);
      wait_exit(2000);
      return 128 + SIGKILL;
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  ~Proc() {
    if (pid > 0 && !exited) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
    }
  }
};

/// Dispatches the bus for ms milliseconds, calling every(now) about each period_us.
template <class F>
void pump(d6::rt::Bus &bus, int ms, int period_us, F every) {
  const int64_t end = d6::rt::now_ns() + static_cast<int64_t>(ms) * 1000000;
  int64_t next = d6::rt::now_ns();
  while (d6::rt::now_ns() < end) {
    const int64_t now = d6::rt::now_ns();
    if (now >= next) {
      every(now);
      next += static_cast<int64_t>(period_us) * 1000;
      if (next < now) next = now;
    }
    bus.handle(0);
    usleep(200);
  }
}

inline std::string slurp(const std::string &path) {
  std::string s;
  if (FILE *f = std::fopen(path.c_str(), "r")) {
    char b[4096];
    size_t n;
    while ((n = std::fread(b, 1, sizeof b, f)) > 0) s.append(b, n);
    std::fclose(f);
  }
  return s;
}

}  // namespace nodetest
