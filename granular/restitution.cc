#include "granular/restitution.h"

#include "granular/material.h"

#include <cmath>

namespace airgrain {

namespace {
// Dimensionless right-hand side: units with m* = 1, impact speed 1, and
//   Hertz:  F = (4/3) u^(3/2) - 2 sqrt(5/6) beta sqrt(2 u^(1/2)) u'   (Y* sqrt(R*) = 1)
//   linear: F = u - 2 beta u'                                        (k_n = 1)
double accel(NormalModel model, double beta, bool limit, double u, double du) {
  double f;
  if (model == NormalModel::hertz) {
    const double up = std::max(u, 0.0);
    f = (4.0 / 3.0) * up * std::sqrt(up) -
        2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(2.0 * std::sqrt(up)) * du;
  } else {
    f = u - 2.0 * beta * du;
  }
  if (limit && f < 0) f = 0;
  return -f;
}
} // namespace

double collision_restitution(NormalModel model, double beta, bool limit_force) {
  // Contact time scale: Hertz ~ 3.2 (dimensionless), linear pi; step fine enough for both.
  const double h = model == NormalModel::hertz ? 3.3 / 4000 : M_PI / 4000;
  double u = 0, du = 1;
  for (int k = 0; k < 400000; ++k) {
    const double k1u = du, k1v = accel(model, beta, limit_force, u, du);
    const double k2u = du + 0.5 * h * k1v,
                 k2v = accel(model, beta, limit_force, u + 0.5 * h * k1u, du + 0.5 * h * k1v);
    const double k3u = du + 0.5 * h * k2v,
                 k3v = accel(model, beta, limit_force, u + 0.5 * h * k2u, du + 0.5 * h * k2v);
    const double k4u = du + h * k3v,
                 k4v = accel(model, beta, limit_force, u + h * k3u, du + h * k3v);
    const double un = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    const double dun = du + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (un <= 0 && k > 0) {
      // linear interpolation of the exit speed at u = 0
      const double s = u / (u - un);
      return -(du + s * (dun - du));
    }
    u = un;
    du = dun;
    if (du < 0 && std::abs(du) < 1e-14 && u > 0) return 0.0; // captured (e -> 0)
  }
  return 0.0;
}

double beta_for_restitution(NormalModel model, double e, bool limit_force,
                            RestitutionMapping mapping) {
  if (mapping == RestitutionMapping::liggghts || e >= 1.0)
    return restitution_beta(std::min(e, 1.0));
  // With the force limit e(beta) keeps falling past beta = -1 (overdamped, still rebounding).
  double lo = limit_force ? -50.0 : -0.999999, hi = 0.0; // e(lo) ~ 1e-5, e(hi) = 1
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (collision_restitution(model, mid, limit_force) > e)
      hi = mid;
    else
      lo = mid;
    if (hi - lo < 1e-12) break;
  }
  return 0.5 * (lo + hi);
}

} // namespace airgrain
