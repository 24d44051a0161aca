// The drivers of this build. A new driver adds its entry here (name, config
// block under driver.NAME, command-line shortcuts, factory); armd is unchanged.
#include <algorithm>
#include <stdexcept>

#include "arm/driver.hpp"
#include "arm/sim_driver.hpp"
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
