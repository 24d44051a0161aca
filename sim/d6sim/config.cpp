#include "d6sim/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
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

void flatten(const YAML::Node &n, const std::string &prefix, std::map<std::string, Params::Value> &out) {
  const auto where = [&] { return " (line " + std::to_string(n.Mark().line + 1) + ")"; };
  if (n.IsMap()) {
    for (const auto &kv : n) {
      const std::string k = kv.first.as<std::string>();
      if (k.empty() || k.find('.') != std::string::npos || k.find('=') != std::string::npos)
        throw ConfigError("config: bad key name '" + k + "'" + where());
      flatten(kv.second, prefix.empty() ? k : prefix + "." + k, out);
    }
    return;
  }
  if (prefix.empty()) throw ConfigError("config: top level must be a mapping");
  Params::Value v;
  if (n.IsSequence()) {
    v.kind = Params::Kind::List;
    for (const auto &e : n) {
      double d;
      if (!e.IsScalar() || !parse_number(e.Scalar(), d))
        throw ConfigError("config: " + prefix + ": list entries must be numbers" + where());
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

std::string json_escape(const std::string &s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o;
}

}  // namespace

Params Params::load_string(const std::string &yaml) {
  Params p;
  try {
    flatten(YAML::Load(yaml), "", p.v_);
  } catch (const YAML::Exception &e) {
    throw ConfigError(std::string("config: ") + e.what());
  }
  return p;
}

Params Params::load_file(const std::string &path) {
  Params p;
  try {
    flatten(YAML::LoadFile(path), "", p.v_);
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

std::string Params::to_json() const {
  std::ostringstream o;
  o.precision(12);
  o << "{";
  bool first = true;
  for (const auto &kv : v_) {
    o << (first ? "" : ", ") << "\"" << json_escape(kv.first) << "\": ";
    first = false;
    const Value &v = kv.second;
    switch (v.kind) {
      case Kind::Number: o << v.num; break;
      case Kind::Bool: o << (v.flag ? "true" : "false"); break;
      case Kind::String: o << "\"" << json_escape(v.str) << "\""; break;
      case Kind::List:
        o << "[";
        for (size_t i = 0; i < v.list.size(); ++i) o << (i ? ", " : "") << v.list[i];
        o << "]";
        break;
    }
  }
  o << "}";
  return o.str();
}

}  // namespace d6sim
