#include "runtime/process.hpp"

#include <dirent.h>

#include <sched.h>
#include <sys/eventfd.h>
#include <sys/mman.h>
#include <unistd.h>

#include <spdlog/sinks/stdout_sinks.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace d6::rt {

namespace {
// Process-wide state of the signal handler (async-signal-safe access only).
volatile std::sig_atomic_t g_stop = 0;
volatile std::sig_atomic_t g_signal = 0;
int g_stop_fd = -1;

void on_signal(int sig) {
  g_stop = 1;
  g_signal = sig;
  if (g_stop_fd >= 0) {
    const uint64_t one = 1;
    ssize_t r = write(g_stop_fd, &one, sizeof one);
    (void)r;
  }
}
}  // namespace

void add_common_options(CLI::App &app, CommonOptions &o) {
  app.add_option("--config", o.config_path, "YAML config file (keys as in --print-config)")->check(CLI::ExistingFile);
  app.add_option("--set", o.sets, "override one config key: key=value (repeatable)");
  app.add_option("--lcm-url", o.lcm_url, "LCM URL of the host bus (overrides lcm.url)");
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn or error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  app.add_flag("--no-realtime", o.no_realtime, "do not request SCHED_FIFO / mlockall");
  app.add_flag("--print-config", o.print_config, "print the effective configuration and exit");
  app.add_option("--stats", o.stats_path, "write the run report (JSON: CPU, loop jitter, latencies) here at exit");
}

int parse_command_line(CLI::App &app, int argc, char **argv, const std::string &name) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp &e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp &e) {
    return app.exit(e);
  } catch (const CLI::ParseError &e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "%s: %s (see --help)\n", name.c_str(), e.what());
    return kExitUsage;
  }
  return -1;
}

void load_config(Config &cfg, const CommonOptions &o) {
  if (!o.config_path.empty()) cfg.load_file(o.config_path);
  for (const auto &s : o.sets) cfg.set(s);
  if (!o.lcm_url.empty()) cfg.set("lcm.url=" + o.lcm_url);
}

void init_logging(const std::string &node, const std::string &level) {
  auto logger = spdlog::stderr_logger_mt(node);
  logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e level=%l node=" + node + " %v");
  logger->set_level(spdlog::level::from_str(level));
  logger->flush_on(spdlog::level::trace);
  spdlog::set_default_logger(logger);
}

int install_stop_handlers() {
  if (g_stop_fd < 0) g_stop_fd = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  return g_stop_fd;
}

bool stop_requested() { return g_stop != 0; }
int stop_signal() { return g_signal; }

bool apply_realtime(int priority, bool enabled) {
  if (!enabled) {
    spdlog::info("event=realtime state=off reason=\"--no-realtime\"");
    return false;
  }
  bool ok = true;
  sched_param sp{};
  sp.sched_priority = priority;
  // Every thread of the process, not only the caller: libraries start their
  // own (LCM's udpm receive thread, Cyclone's), and one left SCHED_OTHER
  // delays what it carries on a loaded machine. Threads started later inherit
  // the policy of the thread that starts them.
  int threads = 0;
  std::string failed;
  if (DIR *d = opendir("/proc/self/task")) {
    while (const dirent *e = readdir(d)) {
      if (e->d_name[0] == '.') continue;
      const pid_t tid = static_cast<pid_t>(std::strtol(e->d_name, nullptr, 10));
      if (tid <= 0) continue;
      ++threads;
      if (sched_setscheduler(tid, SCHED_FIFO, &sp) != 0 && failed.empty()) failed = std::strerror(errno);
    }
    closedir(d);
  } else if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
    failed = std::strerror(errno);
  }
  if (!failed.empty()) {
    spdlog::warn("event=realtime state=unavailable what=SCHED_FIFO priority={} reason=\"{}\" (running SCHED_OTHER)",
                 priority, failed);
    ok = false;
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    spdlog::warn("event=realtime state=unavailable what=mlockall reason=\"{}\"", std::strerror(errno));
    ok = false;
  }
  if (ok) spdlog::info("event=realtime state=on policy=SCHED_FIFO priority={} threads={} mlockall=yes", priority, threads);
  return ok;
}

}  // namespace d6::rt
