// The drivers of this build. A new driver adds its entry here (name, config
// block under driver.NAME, command-line shortcuts, factory); armd is unchanged.
#include <algorithm>
#include <stdexcept>

#include "arm/driver.hpp"
#include "arm/fr3_driver.hpp"
#include "arm/sim_driver.hpp"
#include "lite6/lite6_driver.hpp"
#include "runtime/config.hpp"

namespace d6::arm {

namespace {
std::unique_ptr<ArmDriver> make_sim(const rt::Config &cfg) {
  SimDriverParams p;
  p.host = cfg.str("driver.sim.host");
  p.port = static_cast<int>(cfg.integer("driver.sim.port", 1, 65535));
  p.reply_wait_ms = static_cast<int>(cfg.integer("driver.sim.reply_wait_ms", 0, 100));
  p.link_timeout_ms = static_cast<int>(cfg.integer("driver.sim.link_timeout_ms", 1, 10000));
  try {
    return std::make_unique<SimDriver>(p);
  } catch (const std::invalid_argument &e) {
    throw rt::ConfigError(std::string("driver.sim.host: ") + e.what());
  }
}
std::unique_ptr<ArmDriver> make_fr3(const rt::Config &cfg) {
  Fr3DriverParams p;
  p.host = cfg.str("driver.fr3.host");
  p.port = static_cast<int>(cfg.integer("driver.fr3.port", 1, 65535));
  p.timeout_ms = static_cast<int>(cfg.integer("driver.fr3.timeout_ms", 10, 60000));
  p.limit_fraction = cfg.num_in("driver.fr3.limit_fraction", 0.01, 0.9);
  p.budget_us = cfg.num_in("driver.fr3.budget_us", 10, 1000);
  p.link_timeout_ms = static_cast<int>(cfg.integer("driver.fr3.link_timeout_ms", 5, 10000));
  p.hand_port = static_cast<int>(cfg.integer("driver.fr3.hand_port", 0, 65535));
  p.hand_homing = cfg.flag("driver.fr3.hand_homing");
  p.hand_speed_mps = cfg.num_in("driver.fr3.hand_speed_mps", 0.005, 0.2);
  p.hand_deadband_m = cfg.num_in("driver.fr3.hand_deadband_m", 0.0, 0.02);
  try {
    return std::make_unique<Fr3Driver>(p);
  } catch (const std::invalid_argument &e) {
    throw rt::ConfigError(std::string("driver.fr3: ") + e.what());
  }
}
}  // namespace

const std::vector<DriverInfo> &drivers() {
  static const std::vector<DriverInfo> list = [] {
    std::vector<DriverInfo> v;
    v.push_back(DriverInfo{
        "sim",
        "the simulated arm of `d6sim world` (UDP request/reply on 127.0.0.1)",
        "host: 127.0.0.1       # the world's address (loopback only)\n"
        "port: 7700            # the world's --arm-port\n"
        "reply_wait_ms: 2      # per cycle, wait this long for the reply to this cycle's request\n"
        "link_timeout_ms: 20   # no reply for this long: fault, stop commanding\n",
        {{"--sim-port", "driver.sim.port", "UDP port of the sim world's arm link (driver.sim.port)"}},
        make_sim});
    v.push_back(lite6_driver_info());
    v.push_back(DriverInfo{
        "fr3",
        "a Franka FR3 through FCI protocol v10 (TCP 1337 + 1 kHz UDP), Cartesian pose interpolated to 1 kHz",
        "host: 172.16.0.2      # the robot's FCI address\n"
        "port: 1337            # FCI command port\n"
        "timeout_ms: 2000      # connect and each command response\n"
        "limit_fraction: 0.1   # of the FR3 Cartesian velocity/acceleration/jerk limits (the joint-side IK check binds first)\n"
        "budget_us: 300        # per-cycle computation budget; cycles over it are counted\n"
        "link_timeout_ms: 50   # no robot state for this long: link fault\n"
        "hand_port: 1338       # the Franka Hand's command port on the same host (0: no hand)\n"
        "hand_homing: true     # home the hand once connected\n"
        "hand_speed_mps: 0.1   # finger speed of Move / Grasp\n"
        "hand_deadband_m: 0.002  # a smaller width change sends no new hand command\n",
        {},
        make_fr3});
    std::sort(v.begin(), v.end(), [](const DriverInfo &a, const DriverInfo &b) { return a.name < b.name; });
    return v;
  }();
  return list;
}

const DriverInfo *find_driver(const std::string &name) {
  for (const auto &d : drivers())
    if (d.name == name) return &d;
  return nullptr;
}

}  // namespace d6::arm
