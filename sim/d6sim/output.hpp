#pragma once
/// @file output.hpp
/// What an experiment writes: metrics.json (scalars, arrays, strings; JSON
/// written by nlohmann-json, so every string is escaped), CSV traces, and PNG
/// plots drawn by gnuplot from those traces.
///
/// Every file is written to a temporary name in its directory and renamed
/// into place once complete; a failed write, flush or close throws
/// std::runtime_error naming the file, so a run whose output is incomplete
/// fails (d6sim exits 1) instead of leaving a truncated file that looks good.
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace d6sim {

/// Ordered JSON object of numbers, number arrays, strings and sub-objects.
class Metrics {
 public:
  void num(const std::string &k, double v);  ///< non-finite values become null
  void arr(const std::string &k, const std::vector<double> &v);
  void str(const std::string &k, const std::string &v);
  void strs(const std::string &k, const std::vector<std::string> &v);
  void obj(const std::string &k, const nlohmann::ordered_json &v);
  double get(const std::string &k) const;  ///< a scalar set by num() (NaN if absent)
  std::string json() const;
  /// Writes json() to path (temporary file + rename); throws on any error.
  void write(const std::string &path) const;

 private:
  nlohmann::ordered_json doc_ = nlohmann::ordered_json::object();
  std::map<std::string, double> nums_;
};

/// A CSV table, row by row. Rows go to an anonymous temporary file as they
/// come (memory does not grow with the run's length); column() reads one
/// column back, write() copies the table to its CSV file.
class Trace {
 public:
  explicit Trace(std::vector<std::string> columns);
  void row(const std::vector<double> &values);
  size_t rows() const { return rows_; }
  const std::vector<std::string> &columns() const { return cols_; }
  std::vector<double> column(const std::string &name) const;
  /// Writes the CSV (temporary file + rename); throws on any error.
  void write(const std::string &path) const;

 private:
  struct Closer {
    void operator()(std::FILE *f) const {
      if (f) std::fclose(f);
    }
  };
  std::vector<std::string> cols_;
  std::unique_ptr<std::FILE, Closer> spill_;  // rows × cols doubles, native binary
  size_t rows_ = 0;
};

/// Writes `text` to `path` through a temporary file in the same directory and
/// a rename; throws std::runtime_error("cannot write PATH: reason").
void write_file(const std::string &path, const std::string &text);

/// One curve of a plot: the CSV file, x and y column numbers (1-based), title, style.
struct Curve {
  Curve(std::string csv_, int xcol_, int ycol_, std::string title_, std::string style_ = "lines", int axis_ = 1,
        std::string yexpr_ = "")
      : csv(std::move(csv_)), xcol(xcol_), ycol(ycol_), title(std::move(title_)), style(std::move(style_)),
        axis(axis_), yexpr(std::move(yexpr_)) {}
  std::string csv;
  int xcol, ycol;
  std::string title;
  std::string style;
  int axis;           ///< 1 or 2 (y2)
  std::string yexpr;  ///< gnuplot expression instead of ycol, e.g. "(-$7)"
};
struct Panel {
  Panel(std::string ylabel_, std::vector<Curve> curves_, bool logx_ = false, std::string y2label_ = "")
      : ylabel(std::move(ylabel_)), curves(std::move(curves_)), logx(logx_), y2label(std::move(y2label_)) {}
  std::string ylabel;
  std::vector<Curve> curves;
  bool logx;
  std::string y2label;
};
/// Renders stacked panels sharing an x axis into a PNG with gnuplot, started
/// without a shell (fork/exec; file names and titles are quoted as gnuplot
/// strings, never as shell words). Returns false (with a message on stderr)
/// when gnuplot is missing or fails, or when a signal (SIGINT/SIGTERM)
/// interrupts it: gnuplot is stopped then and the caller's stop flag says
/// why. The metrics and CSVs are still valid.
bool plot_png(const std::string &png, const std::string &title, const std::string &xlabel,
              const std::vector<Panel> &panels, int width = 900, int height_per_panel = 300);

/// A string as a gnuplot single-quoted string literal ('' for a quote; a
/// newline becomes a space, which a single-quoted string cannot hold).
std::string gnuplot_quote(const std::string &s);

std::string format_double(double v);
/// mkdir -p; throws std::runtime_error on failure.
void make_dirs(const std::string &dir);

}  // namespace d6sim
