// d6-launch FILE.yaml: starts the launch file's processes (each in its own
// process group, stdout+stderr prefixed with its name on our stdout and kept
// in OUT/logs/NAME.log), and stops them all (SIGINT, then SIGTERM, then
// SIGKILL, bounded waits, by process group) on SIGINT/SIGTERM, at --duration,
// or when one exits unexpectedly (named with its exit status; exit 1 then).
// After a clean stop the `post:` commands run in order.
#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "launch.hpp"
#include "runtime/bus.hpp"
#include "runtime/clock.hpp"
#include "runtime/process.hpp"

namespace rt = d6::rt;
using d6::launch::LaunchError;
using d6::launch::ProcessSpec;

namespace {

std::string exe_dir() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  std::string p(buf, static_cast<size_t>(n));
  return p.substr(0, p.rfind('/'));
}

std::string abs_dir_of(const std::string &file) {
  char buf[PATH_MAX];
  if (!realpath(file.c_str(), buf)) return ".";
  std::string p(buf);
  return p.substr(0, p.rfind('/'));
}

void mkdirs(const std::string &d) {
  std::string cur;
  std::stringstream ss(d);
  std::string part;
  if (!d.empty() && d[0] == '/') cur = "/";
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    cur += part + "/";
    if (mkdir(cur.c_str(), 0755) != 0 && errno != EEXIST)
      throw std::runtime_error("cannot create " + cur + ": " + std::strerror(errno));
  }
}

std::string describe_status(int st) {
  if (WIFEXITED(st)) return "exit status " + std::to_string(WEXITSTATUS(st));
  if (WIFSIGNALED(st)) return std::string("killed by signal ") + std::to_string(WTERMSIG(st)) + " (" +
                              strsignal(WTERMSIG(st)) + ")";
  return "status " + std::to_string(st);
}

/// One child: its pipe, its log, its line buffer for the prefixed copy.
struct Child {
  ProcessSpec spec;
  int64_t start_at_ns = -1;  ///< when it is due (-1: not yet known)
  pid_t pid = -1;
  int out_fd = -1;
  FILE *log = nullptr;
  std::string line;
  bool exited = false;
  bool skip = false;          ///< --skip: never started here (someone else runs it)
  bool started() const { return pid > 0 || (skip && started_ns >= 0); }
  int status = 0;
  int64_t started_ns = -1;  ///< when it was started (or, skipped, when it was due)
};

pid_t spawn(Child &c, const std::string &log_dir) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const std::string log_path = log_dir + "/" + c.spec.name + ".log";
  c.log = std::fopen(log_path.c_str(), "w");
  if (!c.log) throw std::runtime_error("cannot write " + log_path + ": " + std::strerror(errno));
  std::vector<char *> argv;
  for (auto &a : c.spec.argv) argv.push_back(const_cast<char *>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    setpgid(0, 0);
    signal(SIGPIPE, SIG_DFL);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, 0);
    dup2(fds[1], 1);
    dup2(fds[1], 2);
    for (const auto &e : c.spec.env) setenv(e.first.c_str(), e.second.c_str(), 1);
    if (c.spec.rt_priority > 0) {  // kept across exec; a program that sets its own policy overrides it
      sched_param sp{};
      sp.sched_priority = c.spec.rt_priority;
      if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
        std::fprintf(stderr, "d6-launch: %s: SCHED_FIFO priority %d not permitted (%s): running SCHED_OTHER\n",
                     c.spec.name.c_str(), c.spec.rt_priority, std::strerror(errno));
    }
    execvp(argv[0], argv.data());
    std::fprintf(stderr, "d6-launch: cannot run %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  setpgid(pid, pid);  // also from the parent, so the group exists before any kill
  close(fds[1]);
  c.out_fd = fds[0];
  fcntl(c.out_fd, F_SETFL, O_NONBLOCK);
  c.pid = pid;
  c.started_ns = rt::now_ns();
  return pid;
}

/// Copies what a child wrote: raw into its log, by lines with "name | " onto stdout.
void drain(Child &c, bool flush_partial) {
  if (c.out_fd < 0) return;
  char buf[8192];
  for (;;) {
    const ssize_t n = read(c.out_fd, buf, sizeof buf);
    if (n > 0) {
      std::fwrite(buf, 1, static_cast<size_t>(n), c.log);
      c.line.append(buf, static_cast<size_t>(n));
      size_t nl;
      while ((nl = c.line.find('\n')) != std::string::npos) {
        std::printf("%-12s | %s\n", c.spec.name.c_str(), c.line.substr(0, nl).c_str());
        c.line.erase(0, nl + 1);
      }
      continue;
    }
    if (n == 0) {  // the child closed its end (exited)
      close(c.out_fd);
      c.out_fd = -1;
      flush_partial = true;
    }
    break;
  }
  if (flush_partial && !c.line.empty()) {
    std::printf("%-12s | %s\n", c.spec.name.c_str(), c.line.c_str());
    c.line.clear();
  }
  std::fflush(stdout);
  std::fflush(c.log);
}

/// Reaps exited children (non-blocking). Returns the first one that exited in this call, or nullptr.
Child *reap(std::vector<Child> &cs) {
  Child *first = nullptr;
  for (auto &c : cs) {
    if (c.pid <= 0 || c.exited) continue;
    int st = 0;
    const pid_t r = waitpid(c.pid, &st, WNOHANG);
    if (r == c.pid) {
      c.exited = true;
      c.status = st;
      drain(c, true);
      if (!first) first = &c;
    }
  }
  return first;
}

void pump(std::vector<Child> &cs, int timeout_ms, int extra_fd) {
  std::vector<pollfd> p;
  for (auto &c : cs)
    if (c.out_fd >= 0) p.push_back({c.out_fd, POLLIN, 0});
  if (extra_fd >= 0) p.push_back({extra_fd, POLLIN, 0});
  poll(p.data(), p.size(), timeout_ms);
  for (auto &c : cs) drain(c, false);
}

bool all_exited(const std::vector<Child *> &g) {
  for (const Child *c : g)
    if (c->pid > 0 && !c->exited) return false;
  return true;
}

/// Stops one group: SIGINT, wait, SIGTERM, wait, SIGKILL. Returns the names that needed SIGKILL.
std::vector<std::string> stop_group(std::vector<Child> &all, const std::vector<Child *> &g, double int_wait_s,
                                    double term_wait_s) {
  const struct {
    int sig;
    double wait_s;
  } steps[] = {{SIGINT, int_wait_s}, {SIGTERM, term_wait_s}, {SIGKILL, 2.0}};
  std::vector<std::string> killed;
  for (const auto &st : steps) {
    if (all_exited(g)) break;
    for (Child *c : g)
      if (c->pid > 0 && !c->exited) {
        if (st.sig == SIGKILL) killed.push_back(c->spec.name);
        spdlog::info("event=signal process={} pid={} signal={}", c->spec.name, c->pid, strsignal(st.sig));
        kill(-c->pid, st.sig);
      }
    const int64_t until = rt::now_ns() + static_cast<int64_t>(st.wait_s * 1e9);
    while (!all_exited(g) && rt::now_ns() < until) {
      pump(all, 20, -1);
      reap(all);
    }
  }
  return killed;
}

/// Runs one pre: or post: command to its end (bounded); 0 when it exited 0.
int run_post(const ProcessSpec &spec, const std::string &log_dir, double timeout_s, const char *kind = "post") {
  std::vector<Child> one(1);
  one[0].spec = spec;
  spawn(one[0], log_dir);
  spdlog::info("event={}_start name={} pid={}", kind, spec.name, one[0].pid);
  const int64_t until = rt::now_ns() + static_cast<int64_t>(timeout_s * 1e9);
  while (!one[0].exited && rt::now_ns() < until) {
    pump(one, 50, -1);
    reap(one);
  }
  if (!one[0].exited) {
    spdlog::error("event={}_timeout name={} (stopping it)", kind, spec.name);
    std::vector<Child *> g{&one[0]};
    stop_group(one, g, 1.0, 1.0);
    std::fclose(one[0].log);
    return 1;
  }
  std::fclose(one[0].log);
  const bool ok = WIFEXITED(one[0].status) && WEXITSTATUS(one[0].status) == 0;
  spdlog::log(ok ? spdlog::level::info : spdlog::level::err, "event={}_done name={} result=\"{}\"", kind, spec.name,
              describe_status(one[0].status));
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char **argv) {
  CLI::App app{
      "d6-launch: starts the processes of a launch file, keeps their logs (OUT/logs/NAME.log, and on stdout\n"
      "prefixed with the name), stops them all on SIGINT/SIGTERM, at --duration, or when one exits\n"
      "unexpectedly (naming it and its exit status, exit 1), then runs the file's post: commands. The file's\n"
      "pre: commands run to their end before the processes start (one that fails: exit 1, nothing started).\n"
      "Variables in argv/env: ${out} ${net} ${duration} ${bin} (this binary's directory) ${lcm_url}\n"
      "${launch_dir} ${seed} ${arms}, the file's vars: and --var NAME=VALUE. --arms picks the processes\n"
      "marked `arms: sim` (default) or `arms: emulated` (the leader's arm through the Lite6 driver and lite6-emu).",
      "d6-launch"};
  std::string arms = "sim";
  std::string file, out = "out/launch", net = "local", lcm_url = rt::kDefaultLcmUrl, log_level = "info";
  double duration_s = 0, int_wait_s = 5.0, term_wait_s = 3.0, post_timeout_s = 120.0;
  unsigned long seed = 1;
  std::vector<std::string> var_sets;
  bool dry_run = false;
  std::vector<std::string> skips;
  app.add_option("file", file, "launch file (YAML)")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out, "output directory (logs/, and whatever the processes write there)");
  app.add_option("--net", net, "network condition ${net}: local, good, fair or poor")
      ->check(CLI::IsMember({"local", "good", "fair", "poor"}));
  app.add_option("--duration", duration_s, "stop everything after S seconds (0: run until SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 86400.0));
  auto *url_opt = app.add_option("--lcm-url", lcm_url, "${lcm_url}: the LCM URL the processes share (default: the file's vars.lcm_url, else the runtime's default)");
  app.add_option("--seed", seed, "${seed}");
  app.add_option("--arms", arms, "${arms}: sim (the simulated arms) or emulated (processes marked arms: emulated)")
      ->check(CLI::IsMember({"sim", "emulated"}));
  app.add_option("--var", var_sets, "NAME=VALUE: set a variable (repeatable)");
  app.add_option("--stop-wait", int_wait_s, "seconds to wait after SIGINT before SIGTERM")->check(CLI::Range(0.1, 60.0));
  app.add_option("--term-wait", term_wait_s, "seconds to wait after SIGTERM before SIGKILL")->check(CLI::Range(0.1, 60.0));
  app.add_option("--post-timeout", post_timeout_s, "seconds each pre: or post: command may take")->check(CLI::Range(1.0, 3600.0));
  app.add_flag("--dry-run", dry_run, "print the expanded commands and exit");
  app.add_option("--skip", skips, "NAME: do not start this process (you run it yourself: --dry-run prints its "
                                  "command); what comes after it starts when it would have (repeatable)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn or error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    return app.exit(e) == 0 ? rt::kExitOk : rt::kExitUsage;
  }
  d6::launch::LaunchFile lf;
  std::map<std::string, std::string> vars;
  try {
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    lf = d6::launch::select_arms(d6::launch::parse_launch(ss.str()), arms);
    char fmt[32];
    std::snprintf(fmt, sizeof fmt, "%g", duration_s);
    std::map<std::string, std::string> builtin = {{"out", out},
                                                  {"net", net},
                                                  {"duration", fmt},
                                                  {"bin", exe_dir()},
                                                  {"lcm_url", lcm_url},
                                                  {"launch_dir", abs_dir_of(file)},
                                                  {"seed", std::to_string(seed)},
                                                  {"arms", arms}};
    vars = builtin;
    // A file may give its own lcm_url (a side's own bus); --lcm-url still wins.
    if (lf.vars.count("lcm_url") && url_opt->count() == 0) builtin["lcm_url"] = lf.vars["lcm_url"];
    vars = builtin;
    for (const auto &v : lf.vars) {
      if (v.first == "lcm_url") continue;
      if (builtin.count(v.first)) throw LaunchError("vars." + v.first + ": is a built-in variable");
      vars[v.first] = d6::launch::substitute(v.second, builtin);
    }
    for (const auto &s : var_sets) {
      const size_t eq = s.find('=');
      if (eq == std::string::npos || eq == 0) throw LaunchError("--var " + s + ": expected NAME=VALUE");
      vars[s.substr(0, eq)] = s.substr(eq + 1);
    }
    lf = d6::launch::expand(lf, vars);
  } catch (const std::exception &e) {
    std::fprintf(stderr, "d6-launch: %s: %s\n", file.c_str(), e.what());
    return rt::kExitUsage;
  }
  if (dry_run) {
    for (const auto *list : {&lf.pre, &lf.processes, &lf.post})
      for (const auto &p : *list) {
        std::printf("%s%s:", list == &lf.post ? "post " : list == &lf.pre ? "pre " : "", p.name.c_str());
        for (const auto &e : p.env) std::printf(" %s=%s", e.first.c_str(), e.second.c_str());
        for (const auto &a : p.argv) std::printf(" %s", a.c_str());
        std::printf("\n");
      }
    return rt::kExitOk;
  }
  rt::init_logging("d6-launch", log_level);
  const int stop_fd = rt::install_stop_handlers();
  const std::string log_dir = out + "/logs";
  std::vector<Child> cs(lf.processes.size());
  std::map<std::string, size_t> index;
  try {
    mkdirs(log_dir);
  } catch (const std::exception &e) {
    spdlog::error("event=failure reason=\"{}\"", e.what());
    return rt::kExitFailure;
  }
  for (const auto &p : lf.pre) {
    if (rt::stop_requested()) return rt::kExitOk;
    if (run_post(p, log_dir, post_timeout_s, "pre") != 0) {
      std::fprintf(stderr, "d6-launch: pre command %s failed (see %s/%s.log); nothing started\n", p.name.c_str(),
                   log_dir.c_str(), p.name.c_str());
      return rt::kExitFailure;
    }
  }
  const int64_t t0 = rt::now_ns();
  for (size_t i = 0; i < cs.size(); ++i) {
    cs[i].spec = lf.processes[i];
    index[cs[i].spec.name] = i;
  }
  for (const auto &k : skips) {
    if (!index.count(k)) {
      std::fprintf(stderr, "d6-launch: --skip %s: no such process in %s\n", k.c_str(), file.c_str());
      return rt::kExitUsage;
    }
    cs[index[k]].skip = true;
  }
  std::string failure;  // the unexpected exit, if any
  bool all_started = false;
  int64_t stop_at = 0;
  while (!rt::stop_requested()) {
    const int64_t now = rt::now_ns();
    // Start what is due: after the launch, or after its `after` process started, plus delay_s.
    all_started = true;
    for (auto &c : cs) {
      if (c.started()) continue;
      int64_t base = t0;
      if (!c.spec.after.empty()) {
        const Child &a = cs[index[c.spec.after]];
        if (!a.started()) {
          all_started = false;
          continue;
        }
        base = a.started_ns;
      }
      if (now < base + static_cast<int64_t>(c.spec.delay_s * 1e9)) {
        all_started = false;
        continue;
      }
      if (c.skip) {  // due now: what comes after it starts as if it had
        c.started_ns = now;
        spdlog::info("event=skip process={}", c.spec.name);
        continue;
      }
      try {
        spawn(c, log_dir);
      } catch (const std::exception &e) {
        failure = c.spec.name + ": " + e.what();
        break;
      }
      spdlog::info("event=start process={} pid={} argv0={}", c.spec.name, c.pid, c.spec.argv[0]);
    }
    if (!failure.empty()) break;
    if (all_started && stop_at == 0 && duration_s > 0) stop_at = rt::now_ns() + static_cast<int64_t>(duration_s * 1e9);
    pump(cs, 20, stop_fd);
    if (Child *x = reap(cs)) {
      failure = x->spec.name + " exited unexpectedly (" + describe_status(x->status) + ")";
      break;
    }
    if (stop_at != 0 && rt::now_ns() >= stop_at) {
      spdlog::info("event=duration_elapsed duration_s={}", duration_s);
      break;
    }
  }
  if (rt::stop_requested()) spdlog::info("event=stop_requested signal={}", rt::stop_signal());
  if (!failure.empty()) spdlog::error("event=unexpected_exit reason=\"{}\"", failure);
  // Stop: every process, then the recorders (so they record the others' last messages).
  std::vector<Child *> procs, recorders;
  for (auto &c : cs) (c.spec.recorder ? recorders : procs).push_back(&c);
  auto killed = stop_group(cs, procs, int_wait_s, term_wait_s);
  auto killed_r = stop_group(cs, recorders, int_wait_s, term_wait_s);
  killed.insert(killed.end(), killed_r.begin(), killed_r.end());
  bool unclean = !killed.empty();
  for (auto &c : cs) {
    if (c.pid <= 0) continue;
    drain(c, true);
    if (c.out_fd >= 0) close(c.out_fd);
    std::fclose(c.log);
    spdlog::info("event=stopped process={} result=\"{}\"", c.spec.name, describe_status(c.status));
    if (failure.empty() && !(WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0)) {
      spdlog::error("event=unclean_stop process={} result=\"{}\"", c.spec.name, describe_status(c.status));
      unclean = true;
    }
  }
  for (const auto &k : killed) spdlog::error("event=unclean_stop process={} result=\"needed SIGKILL\"", k);
  if (!failure.empty()) {
    std::fprintf(stderr, "d6-launch: %s\n", failure.c_str());
    return rt::kExitFailure;
  }
  if (unclean) {
    std::fprintf(stderr, "d6-launch: a process did not stop cleanly (see the log above); post: commands skipped\n");
    return rt::kExitFailure;
  }
  int rc = rt::kExitOk;
  for (const auto &p : lf.post) {
    if (run_post(p, log_dir, post_timeout_s) != 0) {
      std::fprintf(stderr, "d6-launch: post command %s failed (see %s/%s.log)\n", p.name.c_str(), log_dir.c_str(),
                   p.name.c_str());
      rc = rt::kExitFailure;
      break;
    }
  }
  return rc;
}
