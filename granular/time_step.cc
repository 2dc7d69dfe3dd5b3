#include "granular/time_step.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace airgrain {

double rayleigh_time(double radius, const Material& m) {
  return M_PI * radius * std::sqrt(m.density / m.shear_modulus()) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

double hertz_contact_time(double m_eff, double r_eff, double e_eff, double v) {
  return 2.87 * std::pow(m_eff * m_eff / (r_eff * e_eff * e_eff * std::max(v, 1e-12)), 0.2);
}

double linear_contact_time(double kn, double m_eff, double restitution) {
  const double l = std::log(restitution);
  // gamma_n / (2 m*) = -beta sqrt(kn/m*)  => omega_d = sqrt(kn/m*) sqrt(1 - beta^2)
  const double beta = l / std::sqrt(l * l + M_PI * M_PI);
  return M_PI / (std::sqrt(kn / m_eff) * std::sqrt(1 - beta * beta));
}

double TimeStepLimits::max_dt() const {
  return std::min(rayleigh_fraction * rayleigh_time, contact_time / steps_per_contact);
}

std::string TimeStepLimits::explain(double dt) const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "dt = %.4g s; Rayleigh time t_R = %.4g s (limit %.2g t_R = %.4g s); contact time "
                "t_c = %.4g s at impact speed %.3g m/s (limit t_c/%.0f = %.4g s); largest safe "
                "dt = %.4g s",
                dt, rayleigh_time, rayleigh_fraction, rayleigh_fraction * rayleigh_time,
                contact_time, impact_speed, steps_per_contact, contact_time / steps_per_contact,
                max_dt());
  return buf;
}

TimeStepLimits time_step_limits(const DemSystem& sys, double v) {
  TimeStepLimits lim;
  lim.impact_speed = v;
  const double r = sys.min_radius();
  const Material& g = sys.settings.grain_material;
  const double m = g.density * 4.0 / 3.0 * M_PI * r * r * r;
  lim.rayleigh_time = rayleigh_time(r, g);
  if (sys.settings.normal_model == NormalModel::hertz) {
    // Hertz with k_n = 4/3 Y* sqrt(R* delta): E* in Johnson's formula is Y*.
    const double y_pp = effective_youngs_modulus(g, g);
    const double t_pp = hertz_contact_time(0.5 * m, 0.5 * r, y_pp, v);
    double t = t_pp;
    if (!sys.walls.empty()) {
      const double y_pw = effective_youngs_modulus(g, sys.settings.wall_material);
      t = std::min(t, hertz_contact_time(m, r, y_pw, v));
    }
    lim.contact_time = t;
  } else {
    double t = linear_contact_time(sys.settings.linear_kn, 0.5 * m, g.restitution);
    if (!sys.walls.empty())
      t = std::min(t, linear_contact_time(sys.settings.linear_kn_wall, m, g.restitution));
    lim.contact_time = t;
    lim.rayleigh_time = 1e300; // not a limit for a prescribed linear stiffness
  }
  return lim;
}

} // namespace airgrain
