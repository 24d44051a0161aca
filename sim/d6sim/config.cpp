#include "d6sim/config.hpp"

#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <set>
#include <sstream>

namespace d6sim {

namespace {

const char *kind_name(Params::Kind k) {
  switch (k) {
    case Params::Kind::Number: return "a number";
    case Params::Kind::Bool: return "a bool (true/false)";
    case Params::Kind::String: return "a string";
    case Params::Kind::List: return "a list of numbers";
  }
  return "?";
}

bool parse_number(const std::string &s, double &out) {
  if (s.empty()) return false;
  char *end = nullptr;
  const double d = std::strtod(s.c_str(), &end);
  while (end && *end == ' ') ++end;
  if (!end || *end != '\0' || !std::isfinite(d)) return false;
  out = d;
  return true;
}

bool parse_bool(const std::string &s, bool &out) {
  if (s == "true" || s == "on" || s == "yes" || s == "1") return out = true, true;
  if (s == "false" || s == "off" || s == "no" || s == "0") return out = false, true;
  return false;
}

std::string trim(const std::string &s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

bool parse_list(std::string s, std::vector<double> &out) {
  s = trim(s);
  if (!s.empty() && s.front() == '[') {
    if (s.back() != ']') return false;
    s = s.substr(1, s.size() - 2);
  }
  out.clear();
  if (trim(s).empty()) return true;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    double d;
    if (!parse_number(trim(item), d)) return false;
    out.push_back(d);
  }
  return true;
}

struct FlattenBudget {
  size_t values = 0;
};

void flatten(const YAML::Node &n, const std::string &prefix, std::map<std::string, Params::Value> &out,
             FlattenBudget &budget, int depth) {
  const auto where = [&] { return " (line " + std::to_string(n.Mark().line + 1) + ")"; };
  if (depth > Params::kMaxDepth)
    throw ConfigError("config: " + prefix + ": nested deeper than " + std::to_string(Params::kMaxDepth) + where());
  if (n.IsMap()) {
    std::set<std::string> seen;
    for (const auto &kv : n) {
      if (!kv.first.IsScalar()) throw ConfigError("config: a key that is not a name" + where());
      const std::string k = kv.first.Scalar();
      // A name: letters, digits, '_' and '-' (it becomes part of a dotted name and a JSON key).
      if (k.empty() || k.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") !=
                           std::string::npos)
        throw ConfigError("config: bad key name '" + k + "'" + where());
      const std::string name = prefix.empty() ? k : prefix + "." + k;
      if (!seen.insert(k).second)
        throw ConfigError("config: duplicate key '" + name + "' (line " + std::to_string(kv.first.Mark().line + 1) +
                          ")");
      flatten(kv.second, name, out, budget, depth + 1);
    }
    return;
  }
  if (++budget.values > Params::kMaxValues)
    throw ConfigError("config: " + prefix + ": more than " + std::to_string(Params::kMaxValues) +
                      " values (anchors/aliases expanding?)" + where());
  if (prefix.empty()) throw ConfigError("config: top level must be a mapping");
  Params::Value v;
  if (n.IsSequence()) {
    v.kind = Params::Kind::List;
    for (const auto &e : n) {
      double d;
      if (!e.IsScalar() || !parse_number(e.Scalar(), d))
        throw ConfigError("config: " + prefix + ": list entries must be numbers" + where());
      if (++budget.values > Params::kMaxValues)
        throw ConfigError("config: " + prefix + ": more than " + std::to_string(Params::kMaxValues) +
                          " values (anchors/aliases expanding?)" + where());
      v.list.push_back(d);
    }
  } else if (n.IsScalar()) {
    const std::string s = n.Scalar();
    if (parse_bool(s, v.flag) && s != "1" && s != "0") {
      v.kind = Params::Kind::Bool;
    } else if (parse_number(s, v.num)) {
      v.kind = Params::Kind::Number;
    } else {
      v.kind = Params::Kind::String;
      v.str = s;
    }
  } else {
    throw ConfigError("config: " + prefix + ": empty value" + where());
  }
  out[prefix] = v;
}

int component_index(const std::string &c) {
  static const char *names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (int i = 0; i < 6; ++i)
    if (c == names[i] || c == std::to_string(i)) return i;
  return -1;
}

}  // namespace

Params Params::load_string(const std::string &yaml) {
  Params p;
  try {
    FlattenBudget b;
    flatten(YAML::Load(yaml), "", p.v_, b, 0);
  } catch (const YAML::Exception &e) {
    throw ConfigError(std::string("config: ") + e.what());
  }
  return p;
}

Params Params::load_file(const std::string &path) {
  Params p;
  struct stat st {};
  if (stat(path.c_str(), &st) != 0)
    throw ConfigError("config: cannot read " + path + ": " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw ConfigError("config: " + path + " is a directory, not a parameter file");
  try {
    FlattenBudget b;
    flatten(YAML::LoadFile(path), "", p.v_, b, 0);
  } catch (const YAML::BadFile &) {
    throw ConfigError("config: cannot read " + path);
  } catch (const YAML::Exception &e) {
    throw ConfigError("config: " + path + ": " + e.what());
  } catch (const ConfigError &e) {
    throw ConfigError(path + ": " + e.what());
  }
  return p;
}

void Params::set(const std::string &assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set '" + assignment + "': expected name=value");
  set(trim(assignment.substr(0, eq)), trim(assignment.substr(eq + 1)));
}

void Params::set(const std::string &name, const std::string &value) {
  auto it = v_.find(name);
  if (it == v_.end()) {
    const auto dot = name.rfind('.');
    if (dot != std::string::npos) {
      auto base = v_.find(name.substr(0, dot));
      const int ci = component_index(name.substr(dot + 1));
      if (base != v_.end() && base->second.kind == Kind::List && base->second.list.size() == 6 && ci >= 0) {
        double d;
        if (!parse_number(value, d))
          throw ConfigError("bad value '" + value + "' for " + name + ": expected a number");
        base->second.list[static_cast<size_t>(ci)] = d;
        overrides_.push_back(name + "=" + value);
        return;
      }
    }
    throw ConfigError("unknown parameter '" + name + "' (see sim/config/params.yaml)");
  }
  Value &v = it->second;
  bool ok = false;
  switch (v.kind) {
    case Kind::Number: ok = parse_number(value, v.num); break;
    case Kind::Bool: ok = parse_bool(value, v.flag); break;
    case Kind::String:
      ok = !value.empty();
      if (ok) v.str = value;
      break;
    case Kind::List: {
      std::vector<double> l;
      ok = parse_list(value, l) && !l.empty() && (v.list.size() != 6 || l.size() == 6);
      if (ok) v.list = l;
      break;
    }
  }
  if (!ok) throw ConfigError("bad value '" + value + "' for " + name + ": expected " + kind_name(v.kind));
  overrides_.push_back(name + "=" + value);
}

const Params::Value &Params::get(const std::string &name, Kind k) const {
  auto it = v_.find(name);
  if (it == v_.end()) throw ConfigError("missing parameter '" + name + "'");
  if (it->second.kind != k) throw ConfigError("parameter '" + name + "' must be " + kind_name(k));
  return it->second;
}

double Params::num(const std::string &n) const { return get(n, Kind::Number).num; }
bool Params::flag(const std::string &n) const { return get(n, Kind::Bool).flag; }
const std::string &Params::str(const std::string &n) const { return get(n, Kind::String).str; }
const std::vector<double> &Params::list(const std::string &n) const { return get(n, Kind::List).list; }

Vec6 Params::vec6(const std::string &n) const {
  const auto &l = list(n);
  if (l.size() != 6) throw ConfigError("parameter '" + n + "' must have 6 entries");
  Vec6 v;
  for (int i = 0; i < 6; ++i) v[i] = l[static_cast<size_t>(i)];
  return v;
}

std::vector<std::string> Params::children(const std::string &prefix) const {
  std::set<std::string> s;
  const std::string p = prefix + ".";
  for (const auto &kv : v_) {
    if (kv.first.compare(0, p.size(), p) != 0) continue;
    const std::string rest = kv.first.substr(p.size());
    s.insert(rest.substr(0, rest.find('.')));
  }
  return {s.begin(), s.end()};
}

std::vector<std::string> Params::keys() const {
  std::vector<std::string> k;
  for (const auto &kv : v_) k.push_back(kv.first);
  return k;
}

nlohmann::ordered_json Params::to_json() const {
  nlohmann::ordered_json o = nlohmann::ordered_json::object();
  for (const auto &kv : v_) {
    const Value &v = kv.second;
    switch (v.kind) {
      case Kind::Number: o[kv.first] = v.num; break;
      case Kind::Bool: o[kv.first] = v.flag; break;
      case Kind::String: o[kv.first] = v.str; break;
      case Kind::List: o[kv.first] = v.list; break;
    }
  }
  return o;
}

namespace {

void in_range(const Params &p, const std::string &key, double lo, double hi, const char *unit) {
  const double v = p.num(key);
  if (!(v >= lo && v <= hi)) {
    std::ostringstream m;
    m << "bad value for " << key << ": must be in [" << lo << ", " << hi << "]" << unit;
    throw ConfigError(m.str());
  }
}

void list_in_range(const Params &p, const std::string &key, double lo, double hi, size_t max_n, const char *unit) {
  const auto &l = p.list(key);
  if (l.empty() || l.size() > max_n)
    throw ConfigError("bad value for " + key + ": needs 1.." + std::to_string(max_n) + " values");
  for (double v : l) {
    if (!(v >= lo && v <= hi)) {
      std::ostringstream m;
      m << "bad value for " << key << ": every value must be in [" << lo << ", " << hi << "]" << unit;
      throw ConfigError(m.str());
    }
  }
}

void one_of(const Params &p, const std::string &key, std::initializer_list<const char *> allowed) {
  const std::string &v = p.str(key);
  std::string names;
  for (const char *a : allowed) {
    if (v == a) return;
    names += (names.empty() ? "" : ", ") + std::string(a);
  }
  throw ConfigError("bad value for " + key + ": expected one of " + names);
}

constexpr double kMaxRunS = 36000.0;  // simulated time of one sweep / bilateral run: 10 h

/// A sweep section's simulated time (settle + the measurement window of each
/// frequency, as the sweep runner computes it).
void sweep_bounds(const Params &p, const std::string &s) {
  list_in_range(p, s + "freqs_hz", 0.01, 100.0, 100, " Hz");
  in_range(p, s + "settle_s", 0.0, 3600.0, " s");
  in_range(p, s + "cycles", 1.0, 1000.0, "");
  in_range(p, s + "min_measure_s", 0.0, 3600.0, " s");
  double total = 0.0;
  for (double f : p.list(s + "freqs_hz")) {
    const double T = 1.0 / f;
    total += p.num(s + "settle_s") + std::max(p.num(s + "cycles"), std::ceil(p.num(s + "min_measure_s") / T)) * T;
  }
  if (total > kMaxRunS)
    throw ConfigError("bad value for " + s + "freqs_hz: the sweep would simulate " + std::to_string(total) +
                      " s (at most " + std::to_string(kMaxRunS) + " s)");
}

}  // namespace

void check_bounds(const Params &p) {
  for (const char *side : {"leader", "follower"}) {
    one_of(p, std::string(side) + ".arm.profile", {"lite6", "fr3"});
    one_of(p, std::string(side) + ".arm.state_report", {"measured", "commanded"});
  }
  one_of(p, "delta6.variant", {"original", "double-springs-roll-pitch"});
  one_of(p, "delta6.sensing", {"fixed", "fixed-wire", "double"});
  one_of(p, "follower.damping_on", {"velocity", "velocity_error"});
  // The world steps every loop: it must run at least as fast as each, and
  // fast enough for the plate contact (ω = sqrt(k/m), stable for ω·dt < 2).
  double need = 0.0;
  std::string why;
  for (const char *k : {"rates.f_c_hz", "rates.f_admt_hz", "rates.f_impd_hz", "rates.f_tele_hz"}) {
    if (p.num(k) > need) {
      need = p.num(k);
      why = k;
    }
  }
  const double k_plate = p.num("plate.stiffness_npm"), m = p.num("delta6.tcp_mass_kg");
  if (k_plate > 0 && m > 0) {
    const double contact = std::sqrt(k_plate / m) / 2.0;
    if (contact > need) {
      need = contact;
      why = "sqrt(plate.stiffness_npm / delta6.tcp_mass_kg) / 2";
    }
  }
  if (p.num("rates.f_physics_hz") < need) {
    std::ostringstream msg;
    msg << "bad value for rates.f_physics_hz: must be at least " << std::ceil(need) << " Hz (" << why << ")";
    throw ConfigError(msg.str());
  }
  sweep_bounds(p, "leader_bode.");
  sweep_bounds(p, "follower_bode.");
  in_range(p, "leader_bode.amplitude_n", 0.0, 100.0, " N");
  in_range(p, "follower_bode.amplitude_m", 0.0, 0.1, " m");
  in_range(p, "collision.velocity", 0.001, 1.0, " m/s");
  in_range(p, "collision.hold_s", 0.0, 3600.0, " s");
  in_range(p, "collision.plate_depth_m", 0.0, 0.5, " m");
  in_range(p, "collision.target_depth_m", 0.0, 0.5, " m");
  double bil = 0.0;
  for (const char *k : {"bilateral.approach_s", "bilateral.press_s", "bilateral.drag_s", "bilateral.lift_s",
                        "bilateral.rest_s"}) {
    in_range(p, k, 0.0, 3600.0, " s");
  }
  in_range(p, "bilateral.repeats", 1.0, 100.0, "");
  if (p.num("bilateral.repeats") != std::floor(p.num("bilateral.repeats")))
    throw ConfigError("bad value for bilateral.repeats: must be a whole number");
  bil = p.num("bilateral.approach_s") + p.num("bilateral.repeats") * (p.num("bilateral.press_s") +
        p.num("bilateral.drag_s") + p.num("bilateral.lift_s") + p.num("bilateral.rest_s"));
  if (bil > kMaxRunS)
    throw ConfigError("bad value for bilateral.repeats: the run would simulate " + std::to_string(bil) +
                      " s (at most " + std::to_string(kMaxRunS) + " s)");
  in_range(p, "bilateral.plate_depth_m", 0.0, 0.5, " m");
  in_range(p, "bilateral.drag_m", -0.5, 0.5, " m");
  in_range(p, "bilateral.press_force_n", 0.0, 100.0, " N");
  list_in_range(p, "calibration.delay_s", 0.0, 1.0, 50, " s");
  list_in_range(p, "calibration.bandwidth_hz", 0.1, 100.0, 50, " Hz");
  list_in_range(p, "calibration.freqs_hz", 0.01, 100.0, 100, " Hz");
}

}  // namespace d6sim
