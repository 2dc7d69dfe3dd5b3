#pragma once
// Added mass, paper Eq. (10) (which the paper neglects for glass in air: rho_a / rho_p = 5e-4):
// the air a grain accelerates moves with it,
//   F_am = C_m rho_a V_p (Du/Dt - dv/dt),
// C_m = 1/2 for an isolated sphere (Auton, Hunt & Prud'homme 1988, J. Fluid Mech. 197, 241), with
// the concentration correction of Zuber (1964, Chem. Eng. Sci. 19, 897):
//   C_m = (1/2) (1 + 2 eps_s) / (1 - eps_s),   eps_s = 1 - phi_a.
// In airgrain-cell it is computed once per air step, explicitly: Du/Dt as the change of the air
// velocity at the grain along its path and dv/dt as the change of the grain velocity, both over
// the last air step (backward differences). The explicit treatment is stable when the added mass
// is below the grain's mass, C_m rho_a V_p < m_p, i.e. rho_p / rho_a > C_m (4 at the air-fraction
// floor 0.3): always true for glass in air; the coupling refuses lighter grains.
#include "core/vec3.h"

namespace airgrain::air_forces {

inline double added_mass_coefficient(double phi) {
  const double eps_s = 1 - phi;
  return 0.5 * (1 + 2 * eps_s) / (1 - eps_s);
}

// F_am for a grain of volume vp in air of density rho at air fraction phi.
inline Vec3 added_mass_force(double rho, double vp, double phi, const Vec3& du_dt,
                             const Vec3& dv_dt) {
  return added_mass_coefficient(phi) * rho * vp * (du_dt - dv_dt);
}

} // namespace airgrain::air_forces
