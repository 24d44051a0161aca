#pragma once
/// @file config.hpp
/// The d6sim parameter set: a YAML file (sim/config/params.yaml) flattened
/// into dotted names, with typed access and `--set name=value` overrides.
/// Every name that can be set exists in the file; an unknown name, or a value
/// of the wrong kind, is a ConfigError whose message names the key.
#include <Eigen/Core>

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
  };

  /// Loads and flattens a YAML file; throws ConfigError (file, line, reason).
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
  std::string to_json() const;

 private:
  const Value &get(const std::string &name, Kind k) const;
  std::map<std::string, Value> v_;
  std::vector<std::string> overrides_;
};

}  // namespace d6sim
