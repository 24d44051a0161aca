#pragma once
/// @file process.hpp
/// What every runtime process does the same way: its options (CLI11), its
/// log lines (spdlog, logfmt-style `key=value`), clean stop on SIGINT/SIGTERM,
/// SCHED_FIFO + mlockall where permitted, and the one-line reason on exit.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/config.hpp"

namespace d6::rt {

/// Options every process has.
struct CommonOptions {
  std::string config_path;          ///< --config FILE.yaml
  std::vector<std::string> sets;    ///< --set key=value (repeatable)
  std::string lcm_url;              ///< --lcm-url (overrides the config's lcm.url)
  std::string log_level = "info";   ///< --log-level trace|debug|info|warn|error
  bool no_realtime = false;         ///< --no-realtime: skip SCHED_FIFO/mlockall
  bool print_config = false;        ///< --print-config: print the effective config and exit
  std::string stats_path;           ///< --stats FILE: write the run report (report.hpp) at exit
};

/// Adds the common options to app.
void add_common_options(CLI::App &app, CommonOptions &o);

/// Parses argv. Returns -1 to go on; otherwise the exit code: 0 after
/// --help (printed on stdout), kExitUsage after a usage error (one line
/// `name: reason (see --help)` on stderr).
int parse_command_line(CLI::App &app, int argc, char **argv, const std::string &name);

/// Loads defaults + --config + --set into cfg (throws ConfigError).
void load_config(Config &cfg, const CommonOptions &o);

/// Log lines: `2026-12-18T10:00:00.123 level=info node=NAME msg...`, on stderr.
void init_logging(const std::string &node, const std::string &level);

/// SIGINT/SIGTERM set the stop flag (and SIGPIPE is ignored). Returns an fd
/// that becomes readable when a stop was requested (for poll loops).
int install_stop_handlers();
bool stop_requested();
/// The signal that requested the stop (0 if none).
int stop_signal();

/// SCHED_FIFO at priority for every thread of the process (those libraries
/// started too, e.g. LCM's receive thread) and mlockall(MCL_CURRENT|MCL_FUTURE). Where not
/// permitted, one warning line and the process goes on. Returns true when
/// both took effect.
bool apply_realtime(int priority, bool enabled);

/// Exit codes of the runtime processes.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,  ///< a run-time failure (the last log line says why)
  kExitUsage = 2,    ///< bad option or config (the message names it)
};

}  // namespace d6::rt
