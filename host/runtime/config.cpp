#include "runtime/config.hpp"

#include <sys/stat.h>

#include <cmath>
#include <sstream>

namespace d6::rt {

namespace {
std::vector<std::string> split_key(const std::string &key) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : key) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}
}  // namespace

Config::Config(const std::string &defaults_yaml) {
  try {
    root_ = YAML::Load(defaults_yaml);
  } catch (const YAML::Exception &e) {
    throw ConfigError(std::string("built-in defaults do not parse: ") + e.what());
  }
}

void Config::overlay(const YAML::Node &src, YAML::Node dst, const std::string &prefix) {
  if (!src.IsMap()) throw ConfigError((prefix.empty() ? std::string("config") : prefix) + ": expected a mapping");
  for (const auto &kv : src) {
    const std::string k = kv.first.as<std::string>();
    const std::string full = prefix.empty() ? k : prefix + "." + k;
    if (!dst[k]) throw ConfigError(full + ": unknown key");
    YAML::Node d = dst[k];
    if (d.IsMap()) {
      overlay(kv.second, d, full);
    } else {
      if (kv.second.IsMap()) throw ConfigError(full + ": expected a value, not a mapping");
      if (d.IsSequence() && !kv.second.IsSequence()) throw ConfigError(full + ": expected a list");
      dst[k] = YAML::Clone(kv.second);
    }
  }
}

void Config::load_file(const std::string &path) {
  struct stat st{};
  if (::stat(path.c_str(), &st) != 0) throw ConfigError(path + ": cannot read the config file");
  if (!S_ISREG(st.st_mode)) throw ConfigError(path + ": not a regular file");
  YAML::Node n;
  try {
    n = YAML::LoadFile(path);
  } catch (const YAML::Exception &e) {
    throw ConfigError(path + ": " + e.what());
  }
  if (n.IsNull()) return;
  overlay(n, root_, "");
}

void Config::set(const std::string &assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw ConfigError("--set '" + assignment + "': expected key=value");
  const std::string key = assignment.substr(0, eq);
  YAML::Node v;
  try {
    v = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception &e) {
    throw ConfigError(key + ": " + e.what());
  }
  // Build {a: {b: v}} and overlay it, so the same checks apply.
  const auto parts = split_key(key);
  YAML::Node tree = v;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    YAML::Node m(YAML::NodeType::Map);
    m[*it] = tree;
    tree = m;
  }
  overlay(tree, root_, "");
}

YAML::Node Config::lookup(const std::string &key) const {
  YAML::Node n = YAML::Clone(root_);
  for (const auto &p : split_key(key)) {
    if (!n.IsMap() || !n[p]) throw ConfigError(key + ": missing");
    n = n[p];
  }
  return n;
}

bool Config::has(const std::string &key) const {
  try {
    lookup(key);
    return true;
  } catch (const ConfigError &) {
    return false;
  }
}

double Config::num(const std::string &key) const {
  const YAML::Node n = lookup(key);
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception &) {
    throw ConfigError(key + ": expected a number");
  }
  if (!std::isfinite(v)) throw ConfigError(key + ": expected a finite number");
  return v;
}

double Config::num_in(const std::string &key, double lo, double hi) const {
  const double v = num(key);
  if (v < lo || v > hi) {
    std::ostringstream o;
    o << key << ": " << v << " is out of range [" << lo << ", " << hi << "]";
    throw ConfigError(o.str());
  }
  return v;
}

long long Config::integer(const std::string &key, long long lo, long long hi) const {
  const double v = num(key);
  if (std::floor(v) != v) throw ConfigError(key + ": expected an integer");
  if (v < static_cast<double>(lo) || v > static_cast<double>(hi)) {
    std::ostringstream o;
    o << key << ": " << v << " is out of range [" << lo << ", " << hi << "]";
    throw ConfigError(o.str());
  }
  return static_cast<long long>(v);
}

std::string Config::str(const std::string &key) const {
  const YAML::Node n = lookup(key);
  if (!n.IsScalar()) throw ConfigError(key + ": expected a string");
  return n.as<std::string>();
}

std::string Config::choice(const std::string &key, const std::vector<std::string> &allowed) const {
  const std::string v = str(key);
  for (const auto &a : allowed)
    if (a == v) return v;
  std::string list;
  for (const auto &a : allowed) list += (list.empty() ? "" : " ") + a;
  throw ConfigError(key + ": '" + v + "' is not one of: " + list);
}

bool Config::flag(const std::string &key) const {
  const YAML::Node n = lookup(key);
  try {
    return n.as<bool>();
  } catch (const YAML::Exception &) {
    throw ConfigError(key + ": expected true or false");
  }
}

std::array<double, 6> Config::vec6(const std::string &key) const {
  const YAML::Node n = lookup(key);
  if (!n.IsSequence() || n.size() != 6) throw ConfigError(key + ": expected a list of 6 numbers");
  std::array<double, 6> v{};
  for (size_t i = 0; i < 6; ++i) {
    try {
      v[i] = n[i].as<double>();
    } catch (const YAML::Exception &) {
      throw ConfigError(key + ": expected a list of 6 numbers");
    }
    if (!std::isfinite(v[i])) throw ConfigError(key + ": expected finite numbers");
  }
  return v;
}

std::string Config::dump() const {
  YAML::Emitter e;
  e << YAML::Flow << root_;
  return e.c_str();
}

}  // namespace d6::rt
