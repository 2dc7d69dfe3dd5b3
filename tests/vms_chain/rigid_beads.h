// The 3D FE chain's beads as rigid beads in granular/ DEM (vms_chain/chain_dynamics.h), the
// fine-against-coarse reference of the lifetime march (docs/chain.md Sec. 8b): the N - 2 inner
// beads between two fixed ones, the same diameter, overlap and Delta p, and the Hertz modulus
// scaled so that the contact force at the overlap is the FE prestress force fe_force.
#pragma once

#include "vms_chain/chain_3d.h"
#include "vms_chain/chain_dynamics.h"
#include "vms_chain/hertz.h"

namespace airgrain::chain {

inline ChainDynamicsSettings rigid_beads_of(const Chain3dSettings& s, double fe_force,
                                            double end_time) {
  ChainDynamicsSettings d;
  d.n_beads = int(s.n_beads) - 2;
  d.supports = EndSupport::fixed_beads;
  d.diameter = 2 * s.radius;
  d.overlap = s.overlap;
  d.pressure_difference = s.air_pressure;
  d.end_time = end_time;
  d.modulus_scale =
      fe_force /
      HertzContactPair::equal_spheres(s.radius, s.youngs_modulus, s.poisson_ratio).force(s.overlap);
  return d;
}

} // namespace airgrain::chain
