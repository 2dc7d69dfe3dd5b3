#pragma once
// Chains (paper Sec. III A, Figs. 5, 8, 10, 12, 13): connected components of the contact network.
// Two grains are bonded when they touch; criteria narrow or widen that:
//   touch_tolerance   grains whose surface gap |x_i − x_j| − r_i − r_j ≤ tolerance count as
//                     touching even without a contact entry (no periodic images here; the
//                     network's own contacts already use the minimum image);
//   not_sliding       only contacts that were not sliding (|F_t| < μ_c |F_n|) — the "adhesive
//                     bridges" the paper conjectures;
//   min_contact_age   only contacts older than this (s) — bridges whose strength grows with
//                     contact time.
// Pairs found only by the tolerance carry no contact history: they have age 0 and are not
// sliding. Wall contacts never bond grains.
//
// P(i), the probability that a bead belongs to a chain of size i: P(i) = i n_i / N, with n_i the
// number of chains of i beads and N the number of beads (isolated beads are chains of size 1).
//
// Mass–size: m ∝ R^D with R the radius of gyration of a chain, D by least squares on ln m vs ln R
// over the chains of at least `min_size` beads (the exponent of Eq. (6)).
#include <cstddef>
#include <vector>

#include "analysis/linear_fit.h"
#include "analysis/snapshot.h"

namespace airgrain::analysis {

struct ChainCriteria {
  double touch_tolerance = 0; // m
  bool not_sliding = false;
  double min_contact_age = 0; // s
};

struct Chains {
  std::size_t n_grains = 0;
  std::vector<std::size_t> chain_of;             // grain row → chain index
  std::vector<std::vector<std::size_t>> members; // rows, by decreasing size
  std::vector<std::size_t> sizes() const;
};

Chains find_chains(const Snapshot& s, const ChainCriteria& criteria);

struct ChainSizeDistribution {
  std::vector<std::size_t> size;        // i, ascending
  std::vector<std::size_t> n_chains;    // n_i
  std::vector<double> bead_probability; // P(i), Σ P = 1
};
ChainSizeDistribution chain_size_distribution(const Chains& chains);

struct ChainShape {
  std::size_t size = 0;
  double mass = 0;               // kg
  double radius_of_gyration = 0; // m, of the grain centres
  Vec3 centre;
};
std::vector<ChainShape> chain_shapes(const Chains& chains, const Snapshot& s, double density);
// Needs at least two chains of ≥ min_size beads with distinct R; throws std::invalid_argument.
LinearFit mass_size_fit(const std::vector<ChainShape>& shapes, std::size_t min_size);

} // namespace airgrain::analysis
