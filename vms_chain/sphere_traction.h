#pragma once
// A traction field over a sphere known at scattered sample directions (the face quadrature points
// of another mesh of the same bead, vms_chain/cross_flow.h), evaluated at any direction: the
// inverse-distance weighting of the `neighbours` samples nearest in direction (Shepard 1968),
//   t(n) = sum_j w_j t_j / sum_j w_j,  w_j = 1 / (|n - n_j|^2 + eps^2),  eps = 1e-9,
// with n and n_j unit vectors from the sphere's centre. Exact for a constant field; first order in
// the sample spacing otherwise. With `mirror_z`, every sample also enters as its mirror image
// through the plane z = 0 (x, y components even, z odd), so that the field is symmetric about it
// (the 3D chain's half model, vms_chain/chain_3d.h).
#include <array>
#include <cstddef>
#include <vector>

namespace airgrain::chain {

class SphereTraction {
public:
  // directions need not be unit vectors (only their direction is used); throws
  // std::invalid_argument for no samples, unequal sizes, a zero or non-finite direction or a
  // non-finite traction, or neighbours = 0
  SphereTraction(const std::vector<std::array<double, 3>>& directions,
                 const std::vector<std::array<double, 3>>& tractions, bool mirror_z,
                 unsigned neighbours = 6);
  std::array<double, 3> operator()(const std::array<double, 3>& direction) const;
  std::size_t n_samples() const { return directions_.size(); }

private:
  std::vector<std::array<double, 3>> directions_, tractions_; // unit directions
  unsigned neighbours_;
};

} // namespace airgrain::chain
