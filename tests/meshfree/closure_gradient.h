#pragma once
// The pressure gradient a coarse drag closure (coupled/air_forces.h) gives a fixed bed, for the
// mesh-free packing tests that compare with Ergun and with the lattice-Boltzmann fit.
#include <cmath>

#include "coupled/air_forces.h"

namespace airgrain::meshfree::test_closures {

// -dp/dx of closure m for a fixed bed of air fraction phi and grain diameter d at superficial
// velocity U: the air's momentum balance phi (-dp/dx) = n k w with w = U / phi and n the grains
// per volume
inline double closure_gradient(DragModel m, double rho, double mu, double phi, double d, double u) {
  const double n = (1 - phi) / (M_PI / 6 * d * d * d);
  return n * air_forces::drag_k(m, rho, mu, phi, u / phi, d) * (u / phi) / phi;
}

} // namespace airgrain::meshfree::test_closures
