#pragma once
// The stress tensor of a sampling volume, paper Eq. (2) with the double sum over j > i (each
// contact once, DESIGN.md §9) (Allen & Tildesley §2.4; Silbert et al., PRE 64, 051302, 2001):
//
//   σ_αβ = −(1/V_k) ( Σ_i m_i C_iα C_iβ  +  Σ_i Σ_{j>i} w_ij r_ijα f_ijβ ),
//
// with C_i = V_i − u the fluctuation velocity (u the mean velocity of the N_k grains whose centres
// lie in V_k), r_ij = x_i − x_j the branch vector from j to i, f_ij the force on i due to j, and
// w_ij the fraction of the branch segment inside V_k (1 for contacts well inside, so that a
// volume cut through a packing counts each contact by the part of it that it holds). A grain–wall
// contact is the segment from the contact point x_i − r_i n to x_i. The paper's text gives
// r_ij = r_j − r_i, which with its minus sign would make the contact part tensile while the kinetic
// part is compressive; the branch x_i − x_j ("from the centre of bead j to bead i", its words)
// makes both compressive: σ is negative under compression (tension-positive convention) and the
// pressure is p = −tr σ / 3.
//
// Contact forces: f_ij = F_n n_ij + F_t,ij, the tangential force vector from the snapshot's
// /contacts/tangential_force (older snapshots without it give the normal part only).
#include <array>
#include <cstddef>
#include <string>
#include <utility>

#include "analysis/snapshot.h"

namespace airgrain::analysis {

using Tensor3 = std::array<std::array<double, 3>, 3>;

struct SamplingVolume {
  Vec3 lo, hi; // an axis-aligned box, m
  double volume() const { return (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z); }
  bool contains(const Vec3& p) const;
  // Fraction of the segment a → b inside the box (slab clipping).
  double fraction_inside(const Vec3& a, const Vec3& b) const;
};

struct StressTensor {
  double time = 0;
  double volume = 0;
  std::size_t n_grains = 0;
  double n_contacts = 0;           // Σ w_ij
  Vec3 mean_velocity;              // u
  double granular_temperature = 0; // T = Σ m |C|² / (3 N_k), J
  Tensor3 kinetic{}, contact{}, total{};
  double pressure() const { return -(total[0][0] + total[1][1] + total[2][2]) / 3; }
};

StressTensor stress_tensor(const Snapshot& s, const SamplingVolume& v, double density);

// "xx", "xz", ... → (α, β); throws std::invalid_argument otherwise.
std::pair<int, int> parse_tensor_component(const std::string& name);

} // namespace airgrain::analysis
