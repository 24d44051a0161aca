#pragma once
/// @file config.hpp
/// The d6sim parameter set: a YAML file (sim/config/params.yaml) flattened
/// into dotted names, with typed access and `--set name=value` overrides.
/// Every name that can be set exists in the file; an unknown name, or a value
/// of the wrong kind, is a ConfigError whose message names the key. A file
/// with a duplicate key, more than kMaxValues values (anchors and aliases
/// count every time they expand) or nesting deeper than kMaxDepth is refused.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace d6sim {

using Vec6 = Eigen::Matrix<double, 6, 1>;

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Params {
 public:
  enum class Kind { Number, Bool, String, List };
  struct Value {
    Kind kind = Kind::Number;
    double num = 0.0;
    bool flag = false;
    std::string str;
    std::vector<double> list;
    bool operator==(const Value &o) const {
      return kind == o.kind && num == o.num && flag == o.flag && str == o.str && list == o.list;
    }
  };

  static constexpr size_t kMaxValues = 10000;  ///< numbers + strings + list entries (params.yaml: ~200)
  static constexpr int kMaxDepth = 16;

  /// Loads and flattens a YAML file; throws ConfigError (file, line, reason),
  /// also for a path that is a directory or cannot be read.
  static Params load_file(const std::string &path);
  /// Same from YAML text (for tests).
  static Params load_string(const std::string &yaml);

  /// Applies "name=value". name is an existing key, or a 6-vector key plus a
  /// component (.x .y .z .roll .pitch .yaw, or .0 … .5). The value must parse
  /// as the key's kind: number, bool (true/false/on/off/yes/no/1/0), string,
  /// or list ("[1, 2, 3]" or "1,2,3"; a 6-vector needs exactly 6 numbers).
  void set(const std::string &assignment);
  void set(const std::string &name, const std::string &value);

  bool has(const std::string &name) const { return v_.count(name) != 0; }
  double num(const std::string &name) const;
  bool flag(const std::string &name) const;
  const std::string &str(const std::string &name) const;
  const std::vector<double> &list(const std::string &name) const;
  /// A list of exactly 6 numbers.
  Vec6 vec6(const std::string &name) const;
  /// Names under a prefix ("network" → "local", "good", … : the next segment), sorted, unique.
  std::vector<std::string> children(const std::string &prefix) const;
  std::vector<std::string> keys() const;
  /// Overrides applied so far ("name=value", in order), for provenance.
  const std::vector<std::string> &overrides() const { return overrides_; }
  /// JSON object of every parameter (flat dotted names).
  nlohmann::ordered_json to_json() const;
  /// Same parameters with the same values and the same overrides applied.
  bool operator==(const Params &o) const { return v_ == o.v_ && overrides_ == o.overrides_; }

 private:
  const Value &get(const std::string &name, Kind k) const;
  std::map<std::string, Value> v_;
  std::vector<std::string> overrides_;
};

/// Bounds that keep a run finite and its output bounded, and the allowed
/// values of the string parameters; throws ConfigError naming the key:
/// experiment durations 0..3600 s, cycles 1..1000, sweep frequencies
/// 0.01..100 Hz (at most 100, each sweep's simulated time ≤ 10 h), collision
/// velocity 1 mm/s..1 m/s, depths 0..0.5 m, bilateral repeats 1..100 (≤ 10 h
/// in all), calibration grids ≤ 50 values per axis, and rates.f_physics_hz at
/// least what the world needs: every loop rate and sqrt(k_plate/m_tcp)/2
/// (the contact's stability).
void check_bounds(const Params &p);

}  // namespace d6sim
