// d6sim: runs the paper's experiments in the ODE world with the real
// controllers and writes metrics.json, CSV traces and PNG plots.
#include <cerrno>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "d6sim/experiments.hpp"
#include "d6sim/session.hpp"
#include "d6sim/world_cmd.hpp"

using namespace d6sim;

static const char *kUsage =
    "usage: d6sim list\n"
    "       d6sim experiment NAME --out DIR [--net local|good|fair|poor] [--set key=value]...\n"
    "                         [--seed N] [--params FILE] [--no-plots]\n"
    "       d6sim world --side leader|follower --arm-port PORT [--counts udp:HOST:PORT] ... (d6sim world --help)\n"
    "       d6sim --help\n"
    "\n"
    "Runs one of the paper's experiments (Sec. V) in the simulated two-arm world\n"
    "(ODE at 1 kHz, arm servo models, Delta6 compliance, the host/control loops\n"
    "at 150 Hz, teleop at 50 Hz through the network emulation of Table I).\n"
    "Writes DIR/metrics.json, CSV traces and PNG plots, and prints a summary.\n"
    "\n"
    "  --out DIR      output directory (created)\n"
    "  --net NAME     network condition for the teleop streams (default local)\n"
    "  --set k=v      override a parameter of the YAML file by its dotted name,\n"
    "                 e.g. leader.B.z=60, leader.notch.enabled=false,\n"
    "                 collision.velocity=0.2, leader_bode.freqs_hz=[1,1.5,2]\n"
    "  --seed N       random seed for network jitter/loss and encoder noise (default 1)\n"
    "  --params FILE  parameter file (default: sim/config/params.yaml of the source tree)\n"
    "  --no-plots     skip gnuplot\n"
    "\n"
    "Exit status: 0 ok, 2 usage or parameter error (the message names the key),\n"
    "1 run-time failure (an output file that cannot be written included: files are\n"
    "written under a temporary name and renamed when complete), 130/143 stopped\n"
    "by SIGINT/SIGTERM (the running session ends at its next physics step, a\n"
    "running gnuplot is stopped; metrics.json is not written, and an earlier\n"
    "run's metrics.json in DIR is removed when a run starts).\n";

// The only process-wide state: the signal that asked the run to stop.
static volatile std::sig_atomic_t g_stop_signal = 0;
static void on_signal(int sig) { g_stop_signal = sig; }

static int usage_error(const std::string &msg) {
  std::cerr << "d6sim: " << msg << " (d6sim --help for usage)\n";
  return 2;
}

static void summary(const std::string &name, const Metrics &m) {
  std::vector<std::string> keys;
  if (name == "leader-bode")
    keys = {"peak_gain_db", "peak_freq_hz", "gain_db_at_1p5hz", "phase_deg_at_1p5hz", "delay_ms_at_1p5hz"};
  else if (name == "follower-bode")
    keys = {"bandwidth_3db_hz", "gain_db_at_1p5hz", "phase_deg_at_1p5hz", "delay_ms_at_1p5hz"};
  else if (name == "collision")
    keys = {"precontact_force_n", "precontact_force_pred_n", "steady_force_n", "steady_z_err_m",
            "stiffness_recovered_npm", "force_overshoot_n"};
  else if (name == "calibrate-leader")
    keys = {"best_delay_s", "best_bandwidth_hz", "best_peak_gain_db", "best_peak_freq_hz", "params_match"};
  else
    keys = {"E_sum_min_j", "E_sum_final_j", "P_sum_avg_w", "contact_force_mean_n", "force_tracking_rmse_n",
            "osc_growth_ratio"};
  for (const auto &k : keys) std::printf("  %-26s %s\n", k.c_str(), format_double(m.get(k)).c_str());
}

int main(int argc, char **argv) {
  // Options (CLI11). --help is ours (kUsage), so the documented text stays
  // the one usage text; every parse error is a usage error (exit 2).
  CLI::App app{"d6sim"};
  app.set_help_flag();
  bool help = false;
  app.add_flag("-h,--help", help);
  CLI::App *list = app.add_subcommand("list");
  CLI::App *help_cmd = app.add_subcommand("help");
  CLI::App *exp = app.add_subcommand("experiment");
  exp->set_help_flag();
  std::string name, seed_text, params_file = D6SIM_DEFAULT_PARAMS;
  std::vector<std::string> sets;
  bool no_plots = false, exp_help = false;
  RunOptions o;
  exp->add_option("NAME", name);
  exp->add_option("--out", o.out_dir)->type_size(1);
  exp->add_option("--net", o.net)->type_size(1);
  exp->add_option("--set", sets)->type_size(1)->allow_extra_args(false);
  exp->add_option("--seed", seed_text)->type_size(1);
  exp->add_option("--params", params_file)->type_size(1);
  exp->add_flag("--no-plots", no_plots);
  exp->add_flag("-h,--help", exp_help);
  if (argc < 2) return usage_error("missing command");
  // `world` has options of its own (d6sim world --help): dispatched before CLI11.
  if (std::string(argv[1]) == "world") return world_main(argc - 1, argv + 1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    std::string what = e.what();
    if (what.empty()) what = "bad command line";
    return usage_error(what);
  }
  if (help || *help_cmd || exp_help) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (*list) {
    for (const auto &e : experiments()) std::printf("%-14s %-11s %s\n", e.name, e.figure, e.summary);
    return 0;
  }
  if (!*exp) return usage_error("missing command");
  if (name.empty()) return usage_error("experiment: missing NAME (d6sim list)");
  const ExperimentInfo *ex = find_experiment(name);
  if (!ex) return usage_error("unknown experiment '" + name + "' (d6sim list)");
  if (exp->count("--seed")) {
    char *end = nullptr;
    errno = 0;
    const unsigned long long v = std::strtoull(seed_text.c_str(), &end, 10);
    if (seed_text.empty() || *end || errno || seed_text[0] == '-')
      return usage_error("--seed: bad value '" + seed_text + "'");
    o.seed = v;
  }
  o.plots = !no_plots;
  o.stop = &g_stop_signal;
  // No SA_RESTART: a blocking wait (gnuplot) returns EINTR and sees the flag.
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  if (o.out_dir.empty()) return usage_error("experiment: --out DIR is required");
  Params p;
  try {
    p = Params::load_file(params_file);
    for (const auto &s : sets) p.set(s);
    validate_params(p);
    check_bounds(p);
    if (!p.has("network." + o.net + ".delay_mean_ms"))
      throw ConfigError("--net: unknown network condition '" + o.net + "' (known: local good fair poor)");
  } catch (const ConfigError &e) {
    return usage_error(e.what());
  }
  const std::string metrics = o.out_dir + "/metrics.json";
  auto interrupted = [&]() {
    const int sig = g_stop_signal;
    std::cerr << "d6sim: " << ex->name << " stopped by " << (sig == SIGTERM ? "SIGTERM" : "SIGINT")
              << " (partial output in " << o.out_dir << ", no metrics.json)\n";
    return 128 + sig;
  };
  try {
    make_dirs(o.out_dir);
    // An earlier run's metrics.json must not look like this run's result.
    if (std::remove(metrics.c_str()) != 0 && errno != ENOENT)
      throw std::runtime_error("cannot remove the earlier " + metrics + ": " + std::strerror(errno));
    Metrics m = ex->run(p, o);
    if (g_stop_signal != 0) return interrupted();  // e.g. during a plot
    m.obj("params", p.to_json());
    m.write(metrics);
    std::printf("d6sim %s (net %s, seed %llu) -> %s\n", ex->name, o.net.c_str(),
                static_cast<unsigned long long>(o.seed), metrics.c_str());
    summary(ex->name, m);
    if (std::fflush(stdout) != 0) throw std::runtime_error("cannot write the summary to stdout");
  } catch (const ConfigError &e) {
    return usage_error(e.what());
  } catch (const Interrupted &) {
    return interrupted();
  } catch (const std::exception &e) {
    std::cerr << "d6sim: " << ex->name << " failed: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
