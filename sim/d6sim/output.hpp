#pragma once
/// @file output.hpp
/// What an experiment writes: metrics.json (scalars and arrays), CSV traces,
/// and PNG plots drawn by gnuplot from those traces.
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace d6sim {

/// Ordered JSON object of numbers, number arrays and strings.
class Metrics {
 public:
  void num(const std::string &k, double v);
  void arr(const std::string &k, const std::vector<double> &v);
  void str(const std::string &k, const std::string &v);
  void raw(const std::string &k, const std::string &json);  ///< pre-formatted JSON value
  double get(const std::string &k) const;                   ///< a scalar set by num() (NaN if absent)
  std::string json() const;
  void write(const std::string &path) const;

 private:
  std::vector<std::pair<std::string, std::string>> items_;
  std::map<std::string, double> nums_;
};

/// A CSV table written column by column.
class Trace {
 public:
  explicit Trace(std::vector<std::string> columns);
  void row(const std::vector<double> &values);
  size_t rows() const { return data_.size(); }
  const std::vector<std::string> &columns() const { return cols_; }
  std::vector<double> column(const std::string &name) const;
  void write(const std::string &path) const;

 private:
  std::vector<std::string> cols_;
  std::vector<std::vector<double>> data_;
};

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
/// Renders stacked panels sharing an x axis into a PNG with gnuplot. Returns
/// false (with a message on stderr) when gnuplot is missing or fails; the
/// metrics and CSVs are still valid then.
bool plot_png(const std::string &png, const std::string &title, const std::string &xlabel,
              const std::vector<Panel> &panels, int width = 900, int height_per_panel = 300);

std::string format_double(double v);
/// mkdir -p; throws std::runtime_error on failure.
void make_dirs(const std::string &dir);

}  // namespace d6sim
