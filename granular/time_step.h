#pragma once
// Time-step safety for the DEM (DESIGN.md §3.3): the Rayleigh time and the Hertz contact time.
//   Rayleigh: t_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766)   (Li, Xu & Thornton 2005)
//   Hertz:    t_H = 2.87 (m*^2 / (R* E*^2 v))^(1/5)              (Johnson 1985, Eq. 11.24),
//             E* the effective modulus 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2, v the impact speed.
//   Linear:   t_c = pi / sqrt(k_n/m* - (gamma_n/2m*)^2)
// A dt is safe when dt <= rayleigh_fraction t_R and dt <= t_c / steps_per_contact.
#include <string>

#include "granular/dem_system.h"

namespace airgrain {

struct TimeStepLimits {
  double rayleigh_time = 0;
  double contact_time = 0; // Hertz (or linear) duration of a collision at the impact speed
  double impact_speed = 0;
  double rayleigh_fraction = 0.2;
  double steps_per_contact = 15;
  double max_dt() const;
  std::string explain(double dt) const;
};

double rayleigh_time(double radius, const Material& m);
double hertz_contact_time(double m_eff, double r_eff, double e_eff, double v);
double linear_contact_time(double kn, double m_eff, double restitution);

// Limits for the smallest grain of `sys` at impact speed `v` (grain-grain and grain-wall).
TimeStepLimits time_step_limits(const DemSystem& sys, double impact_speed);

} // namespace airgrain
