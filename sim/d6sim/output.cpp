#include "d6sim/output.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace d6sim {

std::string format_double(double v) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

static std::string quote(const std::string &s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (c == '\n') {
      o += "\\n";
      continue;
    }
    o += c;
  }
  return o + "\"";
}

void Metrics::num(const std::string &k, double v) {
  items_.emplace_back(k, format_double(v));
  nums_[k] = v;
}
void Metrics::arr(const std::string &k, const std::vector<double> &v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format_double(v[i]);
  items_.emplace_back(k, s + "]");
}
void Metrics::str(const std::string &k, const std::string &v) { items_.emplace_back(k, quote(v)); }
void Metrics::raw(const std::string &k, const std::string &json) { items_.emplace_back(k, json); }
double Metrics::get(const std::string &k) const {
  auto it = nums_.find(k);
  return it == nums_.end() ? NAN : it->second;
}
std::string Metrics::json() const {
  std::string s = "{\n";
  for (size_t i = 0; i < items_.size(); ++i)
    s += "  " + quote(items_[i].first) + ": " + items_[i].second + (i + 1 < items_.size() ? ",\n" : "\n");
  return s + "}\n";
}
void Metrics::write(const std::string &path) const {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << json();
}

Trace::Trace(std::vector<std::string> columns) : cols_(std::move(columns)) {}
void Trace::row(const std::vector<double> &v) {
  if (v.size() != cols_.size()) throw std::logic_error("trace: row width");
  data_.push_back(v);
}
std::vector<double> Trace::column(const std::string &name) const {
  for (size_t c = 0; c < cols_.size(); ++c) {
    if (cols_[c] != name) continue;
    std::vector<double> out;
    out.reserve(data_.size());
    for (const auto &r : data_) out.push_back(r[c]);
    return out;
  }
  throw std::logic_error("trace: no column " + name);
}
void Trace::write(const std::string &path) const {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  for (size_t c = 0; c < cols_.size(); ++c) f << (c ? "," : "") << cols_[c];
  f << "\n";
  char b[40];
  for (const auto &r : data_) {
    for (size_t c = 0; c < r.size(); ++c) {
      std::snprintf(b, sizeof b, "%.9g", r[c]);
      f << (c ? "," : "") << b;
    }
    f << "\n";
  }
}

bool plot_png(const std::string &png, const std::string &title, const std::string &xlabel,
              const std::vector<Panel> &panels, int width, int hpp) {
  const std::string script = png + ".gp";
  {
    std::ofstream g(script);
    if (!g) return false;
    const int h = hpp * static_cast<int>(panels.size()) + 60;
    g << "set terminal pngcairo size " << width << "," << h << " noenhanced font 'sans,9'\n"
      << "set output '" << png << "'\n"
      << "set datafile separator ','\nset key autotitle columnhead\nset grid\n"
      << "set multiplot layout " << panels.size() << ",1 title '" << title << "'\n";
    for (size_t i = 0; i < panels.size(); ++i) {
      const Panel &p = panels[i];
      g << (p.logx ? "set logscale x\n" : "unset logscale x\n");
      g << "set ylabel '" << p.ylabel << "'\n";
      if (!p.y2label.empty()) g << "set y2label '" << p.y2label << "'\nset y2tics\nset ytics nomirror\n";
      else g << "unset y2label\nunset y2tics\nset ytics mirror\n";
      g << (i + 1 == panels.size() ? "set xlabel '" + xlabel + "'\n" : "unset xlabel\n");
      g << "plot ";
      for (size_t c = 0; c < p.curves.size(); ++c) {
        const Curve &cv = p.curves[c];
        g << (c ? ", " : "") << "'" << cv.csv << "' using " << cv.xcol << ":"
          << (cv.yexpr.empty() ? std::to_string(cv.ycol) : cv.yexpr) << " with " << cv.style
          << " title '" << cv.title << "'" << (cv.axis == 2 ? " axes x1y2" : "");
      }
      g << "\n";
    }
    g << "unset multiplot\n";
  }
  const std::string cmd = "gnuplot '" + script + "' 2>'" + png + ".log'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    // pngcairo may be missing: retry with the plain png terminal.
    std::string cmd2 = "sed -i 's/^set terminal pngcairo/set terminal png/' '" + script + "' && " + cmd;
    if (std::system(cmd2.c_str()) != 0) {
      std::cerr << "d6sim: gnuplot failed for " << png << " (see " << png << ".log)\n";
      return false;
    }
  }
  std::remove((png + ".log").c_str());
  return true;
}

void make_dirs(const std::string &dir) {
  std::string cur;
  std::stringstream ss(dir);
  std::string part;
  if (!dir.empty() && dir[0] == '/') cur = "/";
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    cur += part + "/";
    if (mkdir(cur.c_str(), 0755) != 0 && errno != EEXIST)
      throw std::runtime_error("cannot create " + cur + ": " + std::strerror(errno));
  }
}

}  // namespace d6sim
