// lite6-emu: an emulated UFactory Lite6 controller on loopback (see README.md).
#include "d6sim/config.hpp"
#include "d6sim/session.hpp"
#include "lite6-emu/emulator.hpp"
#include "runtime/process.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char **argv) {
  d6sim::Lite6EmuOptions o;
  std::string params = D6SIM_DEFAULT_PARAMS;
  CLI::App app{"Emulated UFactory Lite6 controller: command port 502 and report ports 30001-30003 on loopback, "
               "backed by the Lite6 arm servo model"};
  app.add_option("--bind", o.bind, "address to serve on (127.0.0.0/8 only)")->capture_default_str();
  app.add_option("--cmd-port", o.cmd_port, "command port (0: any free port, -1: off)")->capture_default_str();
  app.add_option("--real-port", o.real_port, "real-time report port (0: any, -1: off)")->capture_default_str();
  app.add_option("--normal-port", o.normal_port, "normal report port (0: any, -1: off)")->capture_default_str();
  app.add_option("--rich-port", o.rich_port, "rich report port (0: any, -1: off)")->capture_default_str();
  app.add_option("--ports-file", o.ports_file, "write the bound ports here once serving");
  app.add_option("--capture", o.capture_file, "record every request frame received (hex, one per line)");
  app.add_option("--summary", o.summary_file, "write a summary (key value lines) at exit");
  app.add_option("--params", params, "simulation parameters (the leader arm profile)")->capture_default_str();
  app.add_option("--version-string", o.version, "register 1's reply")->capture_default_str();
  app.add_option("--max-step-mm", o.max_step_mm, "servo target distance from the pose that raises error 60")
      ->capture_default_str();
  app.add_option("--inject-error", o.inject_error, "controller error code to raise mid-motion (0: none)");
  app.add_option("--inject-after", o.inject_after, "... after this many accepted servo targets");
  app.add_option("--report-fault", o.report_fault, "send one bad report packet: wrong-size|bad-state|bad-mode|truncate|nan");
  app.add_option("--report-fault-port", o.report_fault_port, "real|normal|rich")->capture_default_str();
  app.add_option("--report-fault-after", o.report_fault_after, "report packets before the bad one")
      ->capture_default_str();
  app.add_option("--duration", o.duration_s, "seconds to serve (0: until SIGINT/SIGTERM)");
  app.add_option("--world-arm", o.world_arm_port,
                 "the arm is d6sim world's: its --arm-port on 127.0.0.1 (the sim driver's link); 0: the servo model")
      ->check(CLI::Range(0, 65535));
  app.add_option("--world-wait", o.world_wait_s, "seconds to wait for the world's first reply")
      ->check(CLI::Range(0.1, 120.0));
  CLI11_PARSE(app, argc, argv);
  try {
    const d6sim::Params p = d6sim::Params::load_file(params);
    const d6sim::ArmProfile arm = d6sim::rig_config(p, "leader", 0).arm;
    d6::rt::install_stop_handlers();
    return d6sim::run_lite6_emulator(o, arm, &d6::rt::stop_requested);
  } catch (const std::exception &e) {
    std::fprintf(stderr, "lite6-emu: %s\n", e.what());
    return 2;
  }
}
