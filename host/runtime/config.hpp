#pragma once
/// @file config.hpp
/// The processes' YAML configuration: built-in defaults (a YAML text with the
/// paper's values, shipped in each process), overridden by a file (--config)
/// and by `--set key=value` pairs. Keys are dotted paths ("loop.rate_hz").
/// A key that the defaults do not have, a value of the wrong type or out of
/// range is an error naming the key (ConfigError), never a silent default.
#include <yaml-cpp/yaml.h>

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace d6::rt {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Config {
 public:
  /// defaults_yaml: the complete set of keys with their default values.
  explicit Config(const std::string &defaults_yaml);
  /// Overlays a YAML file; every key in it must exist in the defaults.
  void load_file(const std::string &path);
  /// Overlays one `key=value` (value parsed as YAML).
  void set(const std::string &assignment);

  bool has(const std::string &key) const;
  double num(const std::string &key) const;
  /// num() checked against [lo, hi]; the error names the key and the range.
  double num_in(const std::string &key, double lo, double hi) const;
  long long integer(const std::string &key, long long lo, long long hi) const;
  std::string str(const std::string &key) const;
  /// str() that must be one of allowed.
  std::string choice(const std::string &key, const std::vector<std::string> &allowed) const;
  bool flag(const std::string &key) const;
  std::array<double, 6> vec6(const std::string &key) const;
  /// The effective configuration as YAML (logged at start, kept with a run).
  std::string dump() const;

 private:
  YAML::Node lookup(const std::string &key) const;
  void overlay(const YAML::Node &src, YAML::Node dst, const std::string &prefix);
  YAML::Node root_;
};

}  // namespace d6::rt
