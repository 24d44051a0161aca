#pragma once
// Helpers for the experiment claim tests: the shipped parameters with a
// scratch output directory under the build tree, plots off.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "d6sim/config.hpp"
#include "d6sim/experiments.hpp"

namespace d6test {

inline d6sim::Params params() { return d6sim::Params::load_file(D6SIM_DEFAULT_PARAMS); }

inline d6sim::RunOptions options(const std::string &name, const std::string &net = "local") {
  d6sim::RunOptions o;
  const char *tmp = std::getenv("TMPDIR");
  o.out_dir = std::string(tmp ? tmp : "/tmp") + "/d6sim-test-" + name + "-" + net;
  d6sim::make_dirs(o.out_dir);
  o.net = net;
  o.plots = false;
  return o;
}

inline void show(const char *what, const d6sim::Metrics &m, const char *key) {
  std::printf("  %-34s %-26s %s\n", what, key, d6sim::format_double(m.get(key)).c_str());
}

}  // namespace d6test
