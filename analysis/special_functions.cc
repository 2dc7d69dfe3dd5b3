#include "analysis/special_functions.h"

#include <cmath>
#include <stdexcept>

namespace airgrain::analysis {

double digamma(double x) {
  if (!(x > 0)) throw std::domain_error("digamma: argument must be positive");
  double shift = 0;
  while (x < 8) {
    shift -= 1 / x;
    x += 1;
  }
  // A&S 6.3.18: ψ(x) ~ ln x − 1/2x − Σ B_2n / (2n x^2n).
  const double r = 1 / (x * x);
  return shift + std::log(x) - 0.5 / x -
         r * (1.0 / 12 - r * (1.0 / 120 - r * (1.0 / 252 - r * (1.0 / 240 - r / 132))));
}

double trigamma(double x) {
  if (!(x > 0)) throw std::domain_error("trigamma: argument must be positive");
  double shift = 0;
  while (x < 8) {
    shift += 1 / (x * x);
    x += 1;
  }
  // A&S 6.4.12: ψ'(x) ~ 1/x + 1/2x² + Σ B_2n / x^(2n+1).
  const double r = 1 / (x * x);
  return shift + 1 / x + 0.5 * r +
         r / x * (1.0 / 6 - r * (1.0 / 30 - r * (1.0 / 42 - r * (1.0 / 30 - r * 5.0 / 66))));
}

} // namespace airgrain::analysis
