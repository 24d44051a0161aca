/// @file fuzz_sim_params.cpp
/// Fuzz target: the simulation's parameter layer (sim/d6sim/config.cpp).
/// Byte 0 bit 0 picks the input: a YAML document (Params::load_string), or
/// `--set` assignments, one per line, applied to the shipped params.yaml.
/// Invariants: the only error is a ConfigError (never another exception, a
/// crash or an endless expansion); a failed set changes nothing and a
/// successful one does the same again on a copy (Params ==); what loads
/// has at most kMaxValues values, and its JSON (nlohmann) parses back to the
/// same keys and values; check_bounds accepts or names its reason.
#include <cmath>
#include <cstring>
#include <string>

#include "d6sim/config.hpp"
#include "fuzz.h"

using d6sim::ConfigError;
using d6sim::Params;

namespace {

const Params &shipped() {
  static const Params p = Params::load_file(D6SIM_DEFAULT_PARAMS);
  return p;
}

void check_json(const Params &p) {
  const std::string text = p.to_json().dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  const nlohmann::json back = nlohmann::json::parse(text);  // throws (→ crash) if invalid
  const auto keys = p.keys();
  D6_FUZZ_CHECK(back.is_object() && back.size() == keys.size());
  size_t values = 0;
  for (const auto &k : keys) {
    D6_FUZZ_CHECK(back.contains(k));
    const auto &v = back[k];
    if (v.is_number()) {
      D6_FUZZ_CHECK(std::isfinite(p.num(k)) && v.get<double>() == p.num(k));
      ++values;
    } else if (v.is_boolean()) {
      D6_FUZZ_CHECK(v.get<bool>() == p.flag(k));
      ++values;
    } else if (v.is_array()) {
      const auto &l = p.list(k);
      D6_FUZZ_CHECK(v.size() == l.size());
      for (size_t i = 0; i < l.size(); ++i) D6_FUZZ_CHECK(std::isfinite(l[i]) && v[i].get<double>() == l[i]);
      values += l.size();
    } else {
      D6_FUZZ_CHECK(v.is_string());
      ++values;
    }
  }
  D6_FUZZ_CHECK(values <= Params::kMaxValues);
}

void bounds(const Params &p) {
  try {
    d6sim::check_bounds(p);
  } catch (const ConfigError &e) {
    D6_FUZZ_CHECK(std::strlen(e.what()) > 0);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char *>(data) + 1, size - 1);
  if (data[0] & 1U) {
    try {
      const Params p = Params::load_string(text);
      check_json(p);
      bounds(p);
    } catch (const ConfigError &) {
    }
    return 0;
  }
  // p takes every line; ref takes only the ones that succeeded on p, so a
  // failed set must leave p equal to ref (nothing changed) and a successful
  // one must do the same to both (set is deterministic).
  Params p = shipped();
  Params ref = p;
  size_t at = 0;
  for (int lines = 0; at <= text.size() && lines < 32; ++lines) {
    const size_t nl = std::min(text.find('\n', at), text.size());
    const std::string line = text.substr(at, nl - at);
    at = nl + 1;
    const size_t n_over = p.overrides().size();
    try {
      p.set(line);
      D6_FUZZ_CHECK(p.overrides().size() == n_over + 1);
      ref.set(line);  // throws (→ crash) if it fails the second time
    } catch (const ConfigError &) {
      D6_FUZZ_CHECK(p.overrides().size() == n_over);
    }
    D6_FUZZ_CHECK(p == ref);
  }
  // Unchanged, p is the shipped file (its JSON round trip is the replay's and
  // the YAML branch's): the dump of ~200 keys is most of an input's time.
  if (p.overrides().empty()) return 0;
  check_json(p);
  bounds(p);
  return 0;
}

extern "C" void d6_fuzz_seeds(d6_fuzz_seeds_t *sd) {
  const char *const seeds[] = {
      ("\x01rates:\n  f_physics_hz: 1000\n  f_c_hz: 250\nleader:\n  B: [60, 60, 100, 0.3, 0.3, 0.2]\n"
       "  notch: {enabled: true, f0_hz: 1.0}\n  arm: {profile: lite6}\n"),
      "\x01a: &x [1, 2, 3]\nb: *x\nc: {d: *x, e: yes, f: \"str\\\"q\"}\n",
      "\x01a:\n  b: 1\n  b: 2\n",
      "\x01- 1\n- 2\n",
      "\x00leader.B.z=60\nleader.notch.enabled=false\ncollision.velocity=0.2\nleader_bode.freqs_hz=[1,1.5,2]\n",
      "\x00follower.K.yaw=2\ndelta6.variant=double-springs-roll-pitch\nrates.f_physics_hz=200\n",
      "\x00leader_bode.freqs_hz=[1e-300]\ncollision.hold_s=1e30\nnothing=1\n=3\nleader.B=1,2,3,4,5,6\n",
  };
  for (const char *s : seeds) {
    const size_t n = s[0] == '\0' ? 1 + std::strlen(s + 1) : std::strlen(s);
    d6_fuzz_emit(sd, s, n);
  }
}
