#pragma once
/// @file lite6_emu_process.hpp
/// Starts build/bin/lite6-emu as a child process on free loopback ports (so
/// tests and benchmarks run in parallel without root), waits (bounded) until
/// it serves, and stops it by PID. The summary it writes at exit is read back.
#include <signal.h>
#include <sys/prctl.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

class Lite6EmuProcess {
 public:
  /// emu: the executable; extra: more options (fault injection, ...).
  /// ok() is false (why() says why) when it did not start within 10 s.
  Lite6EmuProcess(const std::string &emu, const std::vector<std::string> &extra) {
    char tmpl[] = "/tmp/lite6-emu-XXXXXX";
    if (!mkdtemp(tmpl)) {
      why_ = "mkdtemp failed";
      return;
    }
    dir_ = tmpl;
    std::vector<std::string> args = {emu, "--bind", "127.0.0.1", "--cmd-port", "0", "--real-port", "0",
                                      "--normal-port", "-1", "--rich-port", "0", "--ports-file", dir_ + "/ports",
                                      "--capture", dir_ + "/capture", "--summary", dir_ + "/summary",
                                      "--duration", "120"};
    args.insert(args.end(), extra.begin(), extra.end());
    pid_ = fork();
    if (pid_ == 0) {
      // A failed CMocka assertion longjmps past the destructor: the emulator
      // still ends with the test process, and after 120 s in any case.
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      std::vector<char *> argv;
      for (auto &a : args) argv.push_back(const_cast<char *>(a.c_str()));
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      std::perror("execv lite6-emu");
      _exit(127);
    }
    for (int i = 0; i < 1000; ++i) {
      std::ifstream f(dir_ + "/ports");
      std::string k;
      int v;
      while (f >> k >> v) ports_[k] = v;
      if (ports_.count("cmd")) return;
      int st;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        why_ = "lite6-emu exited with status " + std::to_string(WEXITSTATUS(st));
        pid_ = -1;
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    why_ = "lite6-emu did not serve within 10 s";
  }
  ~Lite6EmuProcess() {
    stop();
    if (!dir_.empty()) {
      for (const char *f : {"/ports", "/capture", "/summary"}) unlink((dir_ + f).c_str());
      rmdir(dir_.c_str());
    }
  }
  bool ok() const { return ports_.count("cmd") && pid_ > 0; }
  const std::string &why() const { return why_; }
  int port(const std::string &name) const { return ports_.count(name) ? ports_.at(name) : -1; }
  pid_t pid() const { return pid_; }

  /// SIGTERM, wait up to 5 s (then SIGKILL). Returns the exit status (-1: killed / not running).
  int stop(int sig = SIGTERM) {
    if (pid_ <= 0) return -1;
    kill(pid_, sig);
    int st = 0;
    for (int i = 0; i < 500; ++i) {
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, &st, 0);
    pid_ = -1;
    return -1;
  }

  /// The summary (after stop()): key -> the rest of its line.
  std::map<std::string, std::string> summary() const {
    std::map<std::string, std::string> m;
    std::ifstream f(dir_ + "/summary");
    std::string line;
    while (std::getline(f, line)) {
      const size_t sp = line.find(' ');
      if (sp != std::string::npos) m[line.substr(0, sp)] = line.substr(sp + 1);
    }
    return m;
  }
  double summary_num(const std::string &key) const {
    const auto m = summary();
    return m.count(key) ? std::stod(m.at(key)) : -1.0;
  }
  /// Registers of the requests captured so far, in order.
  std::vector<int> captured_registers() const {
    std::vector<int> regs;
    std::ifstream f(dir_ + "/capture");
    std::string line;
    while (std::getline(f, line))
      if (line.size() >= 14) regs.push_back(std::stoi(line.substr(12, 2), nullptr, 16));
    return regs;
  }

 private:
  std::string dir_, why_;
  pid_t pid_ = -1;
  std::map<std::string, int> ports_;
};
