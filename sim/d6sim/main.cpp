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
    "1 run-time failure, 130/143 stopped by SIGINT/SIGTERM (the running session\n"
    "ends at its next physics step; metrics.json is not written).\n";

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
  std::vector<std::string> a(argv + 1, argv + argc);
  if (a.empty()) return usage_error("missing command");
  if (a[0] == "--help" || a[0] == "-h" || a[0] == "help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (a[0] == "world") return world_main(argc - 1, argv + 1);
  if (a[0] == "list") {
    for (const auto &e : experiments()) std::printf("%-14s %-11s %s\n", e.name, e.figure, e.summary);
    return 0;
  }
  if (a[0] != "experiment") return usage_error("unknown command '" + a[0] + "'");
  if (a.size() < 2) return usage_error("experiment: missing NAME (d6sim list)");
  const ExperimentInfo *ex = find_experiment(a[1]);
  if (!ex) return usage_error("unknown experiment '" + a[1] + "' (d6sim list)");
  RunOptions o;
  o.stop = &g_stop_signal;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::string params_file = D6SIM_DEFAULT_PARAMS;
  std::vector<std::string> sets;
  for (size_t i = 2; i < a.size(); ++i) {
    auto value = [&](const char *opt) -> std::string {
      if (i + 1 >= a.size()) throw ConfigError(std::string(opt) + " needs a value");
      return a[++i];
    };
    try {
      if (a[i] == "--out") o.out_dir = value("--out");
      else if (a[i] == "--net") o.net = value("--net");
      else if (a[i] == "--set") sets.push_back(value("--set"));
      else if (a[i] == "--params") params_file = value("--params");
      else if (a[i] == "--no-plots") o.plots = false;
      else if (a[i] == "--seed") {
        const std::string s = value("--seed");
        char *end = nullptr;
        errno = 0;
        const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
        if (s.empty() || *end || errno || s[0] == '-') throw ConfigError("--seed: bad value '" + s + "'");
        o.seed = v;
      } else if (a[i] == "--help" || a[i] == "-h") {
        std::fputs(kUsage, stdout);
        return 0;
      } else {
        throw ConfigError("unknown option '" + a[i] + "'");
      }
    } catch (const ConfigError &e) {
      return usage_error(e.what());
    }
  }
  if (o.out_dir.empty()) return usage_error("experiment: --out DIR is required");
  Params p;
  try {
    p = Params::load_file(params_file);
    for (const auto &s : sets) p.set(s);
    validate_params(p);
    if (!p.has("network." + o.net + ".delay_mean_ms"))
      throw ConfigError("--net: unknown network condition '" + o.net + "' (known: local good fair poor)");
  } catch (const ConfigError &e) {
    return usage_error(e.what());
  }
  try {
    make_dirs(o.out_dir);
    Metrics m = ex->run(p, o);
    m.raw("params", p.to_json());
    m.write(o.out_dir + "/metrics.json");
    std::printf("d6sim %s (net %s, seed %llu) -> %s/metrics.json\n", ex->name, o.net.c_str(),
                static_cast<unsigned long long>(o.seed), o.out_dir.c_str());
    summary(ex->name, m);
  } catch (const ConfigError &e) {
    return usage_error(e.what());
  } catch (const Interrupted &) {
    const int sig = g_stop_signal;
    std::cerr << "d6sim: " << ex->name << " stopped by " << (sig == SIGTERM ? "SIGTERM" : "SIGINT")
              << " (partial output in " << o.out_dir << ")\n";
    return 128 + sig;
  } catch (const std::exception &e) {
    std::cerr << "d6sim: " << ex->name << " failed: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
