#pragma once
// Materials (paper Table I with the errata of DESIGN.md §9) and the effective pair constants the
// contact laws use.
#include <cmath>

namespace airgrain {

struct Material {
  double density = 2500.0;      // kg/m^3 (Table I prints 2.5 kg/m^3: a unit slip)
  double youngs_modulus = 63e9; // Pa (Table I)
  double poisson_ratio = 0.22;  // soda-lime glass (not in the paper)
  double restitution = 0.9;     // normal coefficient of restitution (not in the paper)

  double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }

  static Material glass_beads() { return Material{}; }
  // Plexiglas (PMMA) walls of the cell.
  static Material plexiglas() { return Material{1190.0, 3.2e9, 0.35, 0.9}; }
};

// Effective moduli of a contact between two materials, as LIGGGHTS computes them
// (Di Renzo & Di Maio 2004): 1/Y* = (1-nu1^2)/E1 + (1-nu2^2)/E2,
// 1/G* = 2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2.
inline double effective_youngs_modulus(const Material& a, const Material& b) {
  return 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}
inline double effective_shear_modulus(const Material& a, const Material& b) {
  return 1.0 / (2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus +
                2 * (2 - b.poisson_ratio) * (1 + b.poisson_ratio) / b.youngs_modulus);
}
// beta = ln e / sqrt(ln^2 e + pi^2) (negative for e < 1; LIGGGHTS normal_model_hertz).
inline double restitution_beta(double e) {
  const double l = std::log(e);
  return l / std::sqrt(l * l + M_PI * M_PI);
}

} // namespace airgrain
