#include "launch.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <set>

namespace d6::launch {

namespace {

bool valid_name(const std::string &n) {
  if (n.empty() || n.size() > 64) return false;
  for (char c : n)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}

std::string scalar(const YAML::Node &n, const std::string &where) {
  if (!n.IsScalar()) throw LaunchError(where + ": expected a string");
  return n.as<std::string>();
}

ProcessSpec parse_spec(const YAML::Node &n, const std::string &where, bool post,
                       const std::set<std::string> &earlier) {
  if (!n.IsMap()) throw LaunchError(where + ": expected a map with name and argv");
  ProcessSpec p;
  for (const auto &kv : n) {
    const std::string k = kv.first.as<std::string>();
    const std::string w = where + "." + k;
    if (k == "name") {
      p.name = scalar(kv.second, w);
    } else if (k == "argv") {
      if (!kv.second.IsSequence() || kv.second.size() == 0) throw LaunchError(w + ": expected a non-empty list");
      for (size_t i = 0; i < kv.second.size(); ++i)
        p.argv.push_back(scalar(kv.second[i], w + "[" + std::to_string(i) + "]"));
    } else if (k == "env") {
      if (!kv.second.IsMap()) throw LaunchError(w + ": expected a map NAME: value");
      for (const auto &e : kv.second) {
        const std::string en = e.first.as<std::string>();
        if (en.empty() || en.find('=') != std::string::npos) throw LaunchError(w + ": bad variable name '" + en + "'");
        p.env[en] = scalar(e.second, w + "." + en);
      }
    } else if (k == "after" && !post) {
      p.after = scalar(kv.second, w);
      if (!earlier.count(p.after)) throw LaunchError(w + ": '" + p.after + "' is not an earlier process");
    } else if (k == "delay_s" && !post) {
      double d = NAN;
      try {
        d = kv.second.as<double>();
      } catch (const YAML::Exception &) {
      }
      if (!(d >= 0 && d <= 3600)) throw LaunchError(w + ": expected seconds in [0, 3600]");
      p.delay_s = d;
    } else if (k == "rt_priority" && !post) {
      int r = 0;
      try {
        r = kv.second.as<int>();
      } catch (const YAML::Exception &) {
      }
      if (r < 1 || r > 99) throw LaunchError(w + ": expected a SCHED_FIFO priority in [1, 99]");
      p.rt_priority = r;
    } else if (k == "arms") {
      p.arms = scalar(kv.second, w);
      if (p.arms != "sim" && p.arms != "emulated") throw LaunchError(w + ": expected sim or emulated, got '" + p.arms + "'");
    } else if (k == "role" && !post) {
      const std::string r = scalar(kv.second, w);
      if (r != "recorder" && r != "process") throw LaunchError(w + ": expected recorder or process, got '" + r + "'");
      p.recorder = r == "recorder";
    } else {
      throw LaunchError(w + ": unknown key");
    }
  }
  if (!valid_name(p.name)) throw LaunchError(where + ".name: missing or not [A-Za-z0-9_.-]{1,64}");
  if (p.argv.empty()) throw LaunchError(where + ".argv: missing");
  return p;
}

}  // namespace

LaunchFile parse_launch(const std::string &yaml_text) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception &e) {
    throw LaunchError("YAML: " + std::string(e.what()));
  }
  if (!root.IsMap()) throw LaunchError("expected a map with processes (and optional vars, pre, post)");
  LaunchFile f;
  std::set<std::string> names;
  std::map<std::string, std::set<std::string>> modes;  // name -> its arms values ("" = always)
  for (const auto &kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (k == "vars") {
      if (!kv.second.IsMap()) throw LaunchError("vars: expected a map name: value");
      for (const auto &v : kv.second) f.vars[v.first.as<std::string>()] = scalar(v.second, "vars." + v.first.as<std::string>());
    } else if (k == "processes" || k == "pre" || k == "post") {
      if (!kv.second.IsSequence()) throw LaunchError(k + ": expected a list");
      for (size_t i = 0; i < kv.second.size(); ++i) {
        const std::string where = k + "[" + std::to_string(i) + "]";
        ProcessSpec p = parse_spec(kv.second[i], where, k != "processes", names);
        std::set<std::string> &m = modes[p.name];
        if (!m.empty() && (p.arms.empty() || m.count("") || m.count(p.arms)))
          throw LaunchError(where + ".name: '" + p.name + "' is used twice");
        m.insert(p.arms);
        names.insert(p.name);
        (k == "post" ? f.post : k == "pre" ? f.pre : f.processes).push_back(std::move(p));
      }
    } else {
      throw LaunchError(k + ": unknown key (expected vars, processes, pre, post)");
    }
  }
  if (f.processes.empty()) throw LaunchError("processes: missing or empty");
  return f;
}

LaunchFile select_arms(const LaunchFile &f, const std::string &mode) {
  if (mode != "sim" && mode != "emulated") throw LaunchError("--arms: expected sim or emulated, got '" + mode + "'");
  LaunchFile out;
  out.vars = f.vars;
  std::set<std::string> kept;
  for (const auto *list : {&f.pre, &f.processes, &f.post})
    for (const auto &p : *list) {
      if (!p.arms.empty() && p.arms != mode) continue;
      if (!p.after.empty() && !kept.count(p.after))
        throw LaunchError(p.name + ".after: '" + p.after + "' is not a process of --arms " + mode);
      kept.insert(p.name);
      (list == &f.post ? out.post : list == &f.pre ? out.pre : out.processes).push_back(p);
    }
  if (out.processes.empty()) throw LaunchError("no process for --arms " + mode);
  return out;
}

std::string substitute(const std::string &s, const std::map<std::string, std::string> &vars) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '$') {
      out += s[i];
      continue;
    }
    if (i + 1 < s.size() && s[i + 1] == '$') {
      out += '$';
      ++i;
      continue;
    }
    if (i + 1 >= s.size() || s[i + 1] != '{') {
      out += '$';
      continue;
    }
    const size_t e = s.find('}', i + 2);
    if (e == std::string::npos) throw LaunchError("unclosed ${ in '" + s + "'");
    const std::string name = s.substr(i + 2, e - i - 2);
    const auto it = vars.find(name);
    if (it == vars.end()) throw LaunchError("unknown variable ${" + name + "} in '" + s + "'");
    out += it->second;
    i = e;
  }
  return out;
}

LaunchFile expand(const LaunchFile &f, const std::map<std::string, std::string> &vars) {
  LaunchFile g = f;
  for (auto *list : {&g.pre, &g.processes, &g.post})
    for (auto &p : *list) {
      try {
        for (auto &a : p.argv) a = substitute(a, vars);
        for (auto &e : p.env) e.second = substitute(e.second, vars);
      } catch (const LaunchError &e) {
        throw LaunchError(p.name + ": " + e.what());
      }
    }
  return g;
}

}  // namespace d6::launch
