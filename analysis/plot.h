#pragma once
// PNG plots drawn with core/image.h: line and scatter plots on linear or logarithmic axes, with
// ticks, tick labels, axis labels, a title and a legend; and a heat map (the wavelet scalogram).
// Labels use the built-in 5×7 font, which prints letters in upper case.
#include <string>
#include <vector>

#include "core/image.h"

namespace airgrain::analysis {

struct PlotSeries {
  std::vector<double> x, y;
  std::string label;
  Rgb color{31, 119, 180};
  bool lines = true;
  bool markers = false;
};

// A fixed palette, cycled by index.
Rgb plot_color(int index);

class Plot {
public:
  Plot(std::string title, std::string x_label, std::string y_label);
  Plot& log_x(bool on = true);
  Plot& log_y(bool on = true);
  // Fixed axis ranges (otherwise from the data, with a 5 % margin on linear axes).
  Plot& x_range(double lo, double hi);
  Plot& y_range(double lo, double hi);
  Plot& add(PlotSeries s);
  Plot& add_line(std::vector<double> x, std::vector<double> y, std::string label, int color);
  Plot& add_points(std::vector<double> x, std::vector<double> y, std::string label, int color);
  // Points that are not finite, or not positive on a log axis, are skipped.
  Image render(int width = 720, int height = 480) const;
  void write_png(const std::string& path, int width = 720, int height = 480) const;
  std::size_t n_series() const { return series_.size(); }

private:
  std::string title_, x_label_, y_label_;
  bool log_x_ = false, log_y_ = false;
  bool fixed_x_ = false, fixed_y_ = false;
  double x_lo_ = 0, x_hi_ = 1, y_lo_ = 0, y_hi_ = 1;
  std::vector<PlotSeries> series_;
};

// values[row][column], rows along y (row 0 at the bottom), columns along x; colours from dark
// blue (min) to yellow (max). y_values label the rows (drawn on a log axis when log_y).
Image heat_map(const std::vector<std::vector<double>>& values, double x_lo, double x_hi,
               const std::vector<double>& y_values, bool log_y, const std::string& title,
               const std::string& x_label, const std::string& y_label, int width = 720,
               int height = 480);

// "%.3g" without trailing noise.
std::string format_number(double v);

} // namespace airgrain::analysis
