#include "d6sim/output.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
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

namespace {

[[noreturn]] void write_failed(const std::string &path, int err) {
  throw std::runtime_error("cannot write " + path + ": " + std::strerror(err));
}

/// An output file under construction: PATH.tmp-PID, renamed to PATH by
/// commit(); removed if not committed.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path)
      : path_(std::move(path)), tmp_(path_ + ".tmp-" + std::to_string(getpid())) {
    f_ = std::fopen(tmp_.c_str(), "wb");
    if (!f_) write_failed(path_, errno);
  }
  ~AtomicFile() {
    if (f_) std::fclose(f_);
    if (!committed_) std::remove(tmp_.c_str());
  }
  AtomicFile(const AtomicFile &) = delete;
  AtomicFile &operator=(const AtomicFile &) = delete;
  void put(const char *data, size_t n) {
    if (n > 0 && std::fwrite(data, 1, n, f_) != n) write_failed(path_, errno ? errno : EIO);
  }
  void put(const std::string &s) { put(s.data(), s.size()); }
  void commit() {
    errno = 0;
    const bool flushed = std::fflush(f_) == 0 && !std::ferror(f_);
    const int ferr = errno;
    const int rc = std::fclose(f_);
    const int cerr = errno;
    f_ = nullptr;
    if (!flushed) write_failed(path_, ferr ? ferr : EIO);
    if (rc != 0) write_failed(path_, cerr ? cerr : EIO);
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) write_failed(path_, errno);
    committed_ = true;
  }

 private:
  std::string path_, tmp_;
  std::FILE *f_ = nullptr;
  bool committed_ = false;
};

}  // namespace

void write_file(const std::string &path, const std::string &text) {
  AtomicFile f(path);
  f.put(text);
  f.commit();
}

void Metrics::num(const std::string &k, double v) {
  doc_[k] = std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
  nums_[k] = v;
}
void Metrics::arr(const std::string &k, const std::vector<double> &v) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json());
  doc_[k] = a;
}
void Metrics::str(const std::string &k, const std::string &v) { doc_[k] = v; }
void Metrics::strs(const std::string &k, const std::vector<std::string> &v) { doc_[k] = v; }
void Metrics::obj(const std::string &k, const nlohmann::ordered_json &v) { doc_[k] = v; }
double Metrics::get(const std::string &k) const {
  auto it = nums_.find(k);
  return it == nums_.end() ? NAN : it->second;
}
std::string Metrics::json() const {
  // Invalid UTF-8 in a string (a parameter value, say) is replaced, not thrown.
  return doc_.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}
void Metrics::write(const std::string &path) const { write_file(path, json()); }

Trace::Trace(std::vector<std::string> columns) : cols_(std::move(columns)), spill_(std::tmpfile()) {
  if (!spill_) throw std::runtime_error(std::string("trace: no temporary file: ") + std::strerror(errno));
}
void Trace::row(const std::vector<double> &v) {
  if (v.size() != cols_.size()) throw std::logic_error("trace: row width");
  if (std::fwrite(v.data(), sizeof(double), v.size(), spill_.get()) != v.size())
    throw std::runtime_error(std::string("trace: cannot write its temporary file: ") + std::strerror(errno));
  ++rows_;
}
std::vector<double> Trace::column(const std::string &name) const {
  for (size_t c = 0; c < cols_.size(); ++c) {
    if (cols_[c] != name) continue;
    std::vector<double> out;
    out.reserve(rows_);
    std::vector<double> r(cols_.size());
    std::FILE *f = spill_.get();
    if (std::fflush(f) != 0 || std::fseek(f, 0, SEEK_SET) != 0)
      throw std::runtime_error("trace: cannot read its temporary file");
    for (size_t i = 0; i < rows_; ++i) {
      if (std::fread(r.data(), sizeof(double), r.size(), f) != r.size())
        throw std::runtime_error("trace: cannot read its temporary file");
      out.push_back(r[c]);
    }
    std::fseek(f, 0, SEEK_END);
    return out;
  }
  throw std::logic_error("trace: no column " + name);
}
void Trace::write(const std::string &path) const {
  AtomicFile out(path);
  std::string line;
  for (size_t c = 0; c < cols_.size(); ++c) line += (c ? "," : "") + cols_[c];
  line += "\n";
  out.put(line);
  std::FILE *f = spill_.get();
  if (std::fflush(f) != 0 || std::fseek(f, 0, SEEK_SET) != 0) write_failed(path, errno);
  std::vector<double> r(cols_.size());
  char b[40];
  for (size_t i = 0; i < rows_; ++i) {
    if (std::fread(r.data(), sizeof(double), r.size(), f) != r.size()) write_failed(path, EIO);
    line.clear();
    for (size_t c = 0; c < r.size(); ++c) {
      std::snprintf(b, sizeof b, "%.9g", r[c]);
      if (c) line += ',';
      line += b;
    }
    line += '\n';
    out.put(line);
  }
  std::fseek(f, 0, SEEK_END);
  out.commit();
}

std::string gnuplot_quote(const std::string &s) {
  std::string o = "'";
  for (char c : s) {
    if (c == '\'')
      o += "''";
    else if (c == '\n' || c == '\r')
      o += ' ';
    else
      o += c;
  }
  return o + "'";
}

namespace {

/// Runs `gnuplot SCRIPT` (no shell) with its stderr in LOG. 0 on success,
/// 1 when gnuplot failed or is missing, 2 when a signal interrupted the wait
/// (gnuplot is stopped then).
int run_gnuplot(const std::string &script, const std::string &log) {
  const pid_t pid = fork();
  if (pid < 0) return 1;
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) dup2(fd, STDERR_FILENO);
    const int null = ::open("/dev/null", O_RDWR | O_CLOEXEC);
    if (null >= 0) {
      dup2(null, STDIN_FILENO);
      dup2(null, STDOUT_FILENO);
    }
    execlp("gnuplot", "gnuplot", script.c_str(), static_cast<char *>(nullptr));
    _exit(127);
  }
  int st = 0;
  for (;;) {
    const pid_t r = waitpid(pid, &st, 0);
    if (r == pid) break;
    if (r < 0 && errno == EINTR) {
      // SIGINT/SIGTERM (d6sim's handlers do not restart calls): stop gnuplot.
      kill(pid, SIGTERM);
      while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
      }
      return 2;
    }
    return 1;
  }
  return WIFEXITED(st) && WEXITSTATUS(st) == 0 ? 0 : 1;
}

std::string plot_script(const std::string &terminal, const std::string &png, const std::string &title,
                        const std::string &xlabel, const std::vector<Panel> &panels, int width, int hpp) {
  std::ostringstream g;
  const int h = hpp * static_cast<int>(panels.size()) + 60;
  g << "set terminal " << terminal << " size " << width << "," << h << " noenhanced font 'sans,9'\n"
    << "set output " << gnuplot_quote(png) << "\n"
    << "set datafile separator ','\nset key autotitle columnhead\nset grid\n"
    << "set multiplot layout " << panels.size() << ",1 title " << gnuplot_quote(title) << "\n";
  for (size_t i = 0; i < panels.size(); ++i) {
    const Panel &p = panels[i];
    g << (p.logx ? "set logscale x\n" : "unset logscale x\n");
    g << "set ylabel " << gnuplot_quote(p.ylabel) << "\n";
    if (!p.y2label.empty())
      g << "set y2label " << gnuplot_quote(p.y2label) << "\nset y2tics\nset ytics nomirror\n";
    else
      g << "unset y2label\nunset y2tics\nset ytics mirror\n";
    g << (i + 1 == panels.size() ? "set xlabel " + gnuplot_quote(xlabel) + "\n" : "unset xlabel\n");
    g << "plot ";
    for (size_t c = 0; c < p.curves.size(); ++c) {
      const Curve &cv = p.curves[c];
      g << (c ? ", " : "") << gnuplot_quote(cv.csv) << " using " << cv.xcol << ":"
        << (cv.yexpr.empty() ? std::to_string(cv.ycol) : cv.yexpr) << " with " << cv.style << " title "
        << gnuplot_quote(cv.title) << (cv.axis == 2 ? " axes x1y2" : "");
    }
    g << "\n";
  }
  g << "unset multiplot\n";
  return g.str();
}

}  // namespace

bool plot_png(const std::string &png, const std::string &title, const std::string &xlabel,
              const std::vector<Panel> &panels, int width, int hpp) {
  const std::string script = png + ".gp", log = png + ".log";
  // pngcairo may be missing: then the plain png terminal.
  for (const char *terminal : {"pngcairo", "png"}) {
    try {
      write_file(script, plot_script(terminal, png, title, xlabel, panels, width, hpp));
    } catch (const std::exception &e) {
      std::cerr << "d6sim: " << e.what() << "\n";
      return false;
    }
    const int rc = run_gnuplot(script, log);
    if (rc == 0) {
      std::remove(log.c_str());
      return true;
    }
    if (rc == 2) {
      std::cerr << "d6sim: gnuplot for " << png << " stopped by a signal\n";
      return false;
    }
  }
  std::cerr << "d6sim: gnuplot failed for " << png << " (see " << log << ")\n";
  return false;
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
