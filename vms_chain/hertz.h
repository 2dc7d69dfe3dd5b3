#pragma once
// Hertz theory of two elastic spheres in frictionless contact and the stresses on the axis of
// symmetry below the contact (Hertz 1882; Huber 1904; Johnson, Contact Mechanics, 1985, Sec. 4.2
// and Eqs. (3.45)); the references the Galerkin bead model is checked against.
#include <cmath>

namespace airgrain::chain {

// Contact of two spheres: effective radius R* = 1 / (1/R1 + 1/R2) and effective modulus
// E* = 1 / ((1 - nu1^2)/E1 + (1 - nu2^2)/E2).
struct HertzContactPair {
  double r_eff = 0; // R* [m]
  double e_eff = 0; // E* [Pa]

  static HertzContactPair equal_spheres(double radius, double youngs, double poisson) {
    return {0.5 * radius, youngs / (2.0 * (1.0 - poisson * poisson))};
  }
  // One sphere on a rigid frictionless plane.
  static HertzContactPair sphere_on_rigid_plane(double radius, double youngs, double poisson) {
    return {radius, youngs / (1.0 - poisson * poisson)};
  }

  // Johnson Eq. (4.22)-(4.23) in terms of the mutual approach delta:
  //   a = sqrt(R* delta),  F = (4/3) E* sqrt(R*) delta^(3/2),  p0 = 3 F / (2 pi a^2).
  double contact_radius(double delta) const { return std::sqrt(r_eff * delta); }
  double force(double delta) const {
    return 4.0 / 3.0 * e_eff * std::sqrt(r_eff) * std::pow(delta, 1.5);
  }
  double peak_pressure(double delta) const {
    const double a = contact_radius(delta);
    return 3.0 * force(delta) / (2.0 * M_PI * a * a);
  }
  // In terms of the load F: a = (3 F R* / (4 E*))^(1/3), delta = a^2 / R*.
  double contact_radius_at_force(double f) const {
    return std::cbrt(3.0 * f * r_eff / (4.0 * e_eff));
  }
  double peak_pressure_at_force(double f) const {
    const double a = contact_radius_at_force(f);
    return 3.0 * f / (2.0 * M_PI * a * a);
  }
  // Normal contact stiffness dF/d delta = 2 E* a (Johnson Eq. (4.24) differentiated).
  double normal_stiffness(double delta) const { return 2.0 * e_eff * contact_radius(delta); }
  // Rolling (tilting) stiffness of a circular patch of radius a held in place: a rigid flat punch
  // tilted on a half-space, M = 8 G a^3 theta / (3 (1 - nu)) = (4/3) E/(1 - nu^2) a^3 theta (the
  // static rocking stiffness of a rigid circular footing, Borowicka 1943), the compliances of two
  // bodies adding: M = (4/3) E* a^3 theta_rel. For a Hertz contact (4/3) E* a^3 = F R*: it is the
  // moment of the Hertz pressure carried along by the material by the shift theta_rel R* of the
  // rolling surfaces (docs/chain.md, Sec. 8).
  double rolling_stiffness(double delta) const {
    const double a = contact_radius(delta);
    return 4.0 / 3.0 * e_eff * a * a * a;
  }
  // Lift-off of the patch edge of a flat punch tilted under the load F (the tilt pressure
  // 3 M y / (2 pi a^3 sqrt(a^2 - r^2)) cancels the punch pressure F / (2 pi a sqrt(a^2 - r^2)) at
  // y = -a): M = F a / 3. A Hertz pressure vanishes at the edge, so there the edge lifts at once.
  double flat_punch_liftoff_moment(double delta) const {
    return force(delta) * contact_radius(delta) / 3.0;
  }
};

// Mindlin (1949): tangential stiffness of a Hertz contact of identical spheres at no slip,
// k_t = 8 G* a with 1/G* = 2 (2 - nu)(1 + nu)/E per sphere pair (both spheres counted).
inline double mindlin_tangential_stiffness(double contact_radius, double youngs, double poisson) {
  const double g_eff = 1.0 / (2.0 * 2.0 * (2.0 - poisson) * (1.0 + poisson) / youngs);
  return 8.0 * g_eff * contact_radius;
}

// Stresses on the axis r = 0 at depth z below the centre of the contact (Huber 1904; Johnson
// Eqs. (3.45) for the Hertz pressure p = p0 sqrt(1 - r^2/a^2)):
//   sigma_r / p0 = -(1 + nu) (1 - (z/a) atan(a/z)) + 1 / (2 (1 + z^2/a^2)),
//   sigma_z / p0 = -1 / (1 + z^2/a^2),
// and the principal shear tau_1 = |sigma_z - sigma_r| / 2 (sigma_theta = sigma_r on the axis).
struct HuberAxisStress {
  double sigma_r, sigma_z;
  double max_shear() const { return 0.5 * std::abs(sigma_z - sigma_r); }
};
inline HuberAxisStress huber_axis_stress(double depth_over_a, double poisson) {
  const double z = depth_over_a;
  const double s = 1.0 / (1.0 + z * z);
  const double sr =
      (z > 0 ? -(1.0 + poisson) * (1.0 - z * std::atan(1.0 / z)) : -(1.0 + poisson)) + 0.5 * s;
  return {sr, -s};
}
// The maximum of tau_1 / p0 on the axis and its depth z/a (golden-section search on [0, 2]).
struct AxisShearPeak {
  double value, depth_over_a;
};
inline AxisShearPeak huber_max_shear(double poisson) {
  double lo = 0.0, hi = 2.0;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int k = 0; k < 100; ++k) {
    const double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    if (huber_axis_stress(x1, poisson).max_shear() > huber_axis_stress(x2, poisson).max_shear())
      hi = x2;
    else
      lo = x1;
  }
  const double z = 0.5 * (lo + hi);
  return {huber_axis_stress(z, poisson).max_shear(), z};
}

} // namespace airgrain::chain
