#pragma once
/// @file launch.hpp
/// d6-launch's launch file: a YAML list of processes (name, argv, optional
/// env, `after: NAME` + `delay_s`, `role: recorder`, `rt_priority`) and `post:` commands,
/// env, `after: NAME` + `delay_s`, `role: recorder`), `pre:` commands (run in
/// order before the processes start) and `post:` commands,
/// with `${var}` substitution. Parsing and substitution are pure (tested on
/// their own); running is in main.cpp.
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace d6::launch {

struct LaunchError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ProcessSpec {
  std::string name;
  std::vector<std::string> argv;
  std::map<std::string, std::string> env;
  std::string after;     ///< start this long (delay_s) after that process started ("" = after the launch)
  double delay_s = 0.0;
  bool recorder = false;  ///< role: recorder: stopped last, after every other process
  int rt_priority = 0;    ///< rt_priority: SCHED_FIFO priority it is started with (0: inherited policy)
  std::string arms;       ///< `arms: sim|emulated`: only in that arms mode (d6-launch --arms); "" = always
};

struct LaunchFile {
  std::map<std::string, std::string> vars;  ///< `vars:` defaults
  std::vector<ProcessSpec> processes;
  std::vector<ProcessSpec> pre;   ///< run in order before the processes; one that fails stops the launch
  std::vector<ProcessSpec> post;  ///< run in order after a clean stop (name, argv, env)
};

/// Parses the YAML text; errors name the entry and key ("processes[2].argv: ...").
/// Names are unique, [A-Za-z0-9_.-]+; `after` names an earlier process.
LaunchFile parse_launch(const std::string &yaml_text);

/// Replaces every ${name} in s from vars; "$$" is a literal "$". An unknown
/// name or an unclosed ${ is a LaunchError naming it.
std::string substitute(const std::string &s, const std::map<std::string, std::string> &vars);

/// The processes and post commands of one arms mode ("sim" or "emulated",
/// d6-launch --arms): those without `arms:` and those whose `arms:` is the
/// mode. A name may appear twice in a file only for two different modes.
/// An `after:` that names a process of the other mode only is a LaunchError.
LaunchFile select_arms(const LaunchFile &f, const std::string &mode);

/// Substitutes argv, env values of every process and post command.
LaunchFile expand(const LaunchFile &f, const std::map<std::string, std::string> &vars);

}  // namespace d6::launch
