#include "analysis/linear_fit.h"

#include <cmath>
#include <stdexcept>

namespace airgrain::analysis {

LinearFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 2)
    throw std::invalid_argument("fit_line: needs at least two (x, y) pairs");
  const double n = double(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (!(sxx > 0)) throw std::invalid_argument("fit_line: all x are equal");
  LinearFit f;
  f.n = x.size();
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double rss = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = y[i] - f.intercept - f.slope * x[i];
    rss += r * r;
  }
  const double s2 = x.size() > 2 ? rss / (n - 2) : 0.0;
  f.slope_error = std::sqrt(s2 / sxx);
  f.intercept_error = std::sqrt(s2 * (1 / n + mx * mx / sxx));
  f.r_squared = syy > 0 ? 1 - rss / syy : 1.0;
  return f;
}

} // namespace airgrain::analysis
