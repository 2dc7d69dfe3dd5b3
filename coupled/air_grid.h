#pragma once
// The staggered finite-volume grid of the coarse air model (DESIGN.md §3.4): pressure and air
// fraction at cell centres, velocity component c on the faces normal to c (MAC layout).
// Each side of the box is periodic (both sides of a direction), a no-slip wall, or open to the
// atmosphere (p = p_atm, zero normal gradient of the velocity).
//
// Two coordinate systems share one code path through metric factors:
//  - cartesian (the slab): directions (x, y, z); x periodic (the unrolled circumference), walls at
//    y = 0 and y = t (the gap), the floor z = 0 a wall, the top open;
//  - cylindrical (the sector and the annulus): directions (theta, r, z) with h[0] = dtheta (rad),
//    origin[0] = theta_0, origin[1] = R_0 (inner radius), theta periodic (sector angle or 2 pi),
//    walls at r = R_0 and r = R_1 (the cylinders). The direction order (theta, r, z) keeps the
//    slab's roles (0 along the circumference, 1 across the gap) so that a large mean radius is the
//    slab.
// The physical length of one index step along direction d at radius r is r h[0] for d = 0 in
// cylindrical coordinates and h[d] otherwise (the scale factors 1, r, 1 of (r, theta, z)); control
// volumes and face areas follow from it (volume r dr dtheta dz, theta face dr dz, r face
// r dtheta dz, z face r dr dtheta). With cartesian coordinates every factor is 1.
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "core/vec3.h"

namespace airgrain {

enum class AirBoundary { periodic, wall, open };
enum class AirCoordinates { cartesian, cylindrical };

struct AirGrid {
  std::array<int, 3> n{1, 1, 1};    // cells per direction
  std::array<double, 3> h{1, 1, 1}; // cell size per direction (m; rad for theta)
  Vec3 origin{};
  AirCoordinates coordinates = AirCoordinates::cartesian;
  // side[d][0]: the low side of direction d, side[d][1]: the high side
  std::array<std::array<AirBoundary, 2>, 3> side{{{AirBoundary::periodic, AirBoundary::periodic},
                                                  {AirBoundary::wall, AirBoundary::wall},
                                                  {AirBoundary::wall, AirBoundary::open}}};

  bool cylindrical() const { return coordinates == AirCoordinates::cylindrical; }
  bool periodic(int d) const { return side[d][0] == AirBoundary::periodic; }
  double length(int d) const { return n[d] * h[d]; }
  std::size_t n_cells() const { return std::size_t(n[0]) * n[1] * n[2]; }
  // Nodes of the grid of component c along direction d: faces along c, centres otherwise.
  int nodes(int c, int d) const { return d == c && !periodic(d) ? n[d] + 1 : n[d]; }
  std::array<int, 3> dims(int c) const { return {nodes(c, 0), nodes(c, 1), nodes(c, 2)}; }
  std::size_t n_faces(int c) const { return std::size_t(nodes(c, 0)) * nodes(c, 1) * nodes(c, 2); }
  std::size_t cell_index(int i, int j, int k) const {
    return (std::size_t(k) * n[1] + j) * n[0] + i;
  }
  std::size_t face_index(int c, int i, int j, int k) const {
    return (std::size_t(k) * nodes(c, 1) + j) * nodes(c, 0) + i;
  }
  // Coordinate of node index q along d for component c (c = -1: cell centres).
  double node_coordinate(int c, int d, int q) const {
    return origin[d] + (d == c ? q : q + 0.5) * h[d];
  }
  // A face of component c that is a wall: its velocity is fixed at zero (not an unknown).
  bool fixed_face(int c, int q) const {
    if (periodic(c)) return false;
    return (q == 0 && side[c][0] == AirBoundary::wall) ||
           (q == n[c] && side[c][1] == AirBoundary::wall);
  }

  // --- metric (all factors 1 in cartesian coordinates) ---
  // Radius of the nodes of component c (c = -1: cell centres) with index q1 along direction 1.
  double radius(int c, int q1) const { return cylindrical() ? node_coordinate(c, 1, q1) : 1.0; }
  // Physical length of one index step along d at radius r.
  double step_length(int d, double r) const { return d == 0 && cylindrical() ? r * h[0] : h[d]; }
  // Control volume of the nodes of component c (c = -1: a pressure cell) with index q1 along 1:
  // r dtheta dr dz (the r-face volume r_f dtheta dr dz is exact: (r+^2 - r-^2)/2 = r_f dr).
  double volume(int c, int q1) const { return step_length(0, radius(c, q1)) * h[1] * h[2]; }
  // Area of the side s (0 low, 1 high) normal to d of the control volume of node (c, q1).
  double face_area(int c, int q1, int d, int s) const {
    const double r = radius(c, q1) + (d == 1 && cylindrical() ? (s - 0.5) * h[1] : 0.0);
    double a = 1;
    for (int e = 0; e < 3; ++e)
      if (e != d) a *= step_length(e, r);
    return a;
  }
  // Area of the pressure-cell face on which the node (d, q1) of component d sits.
  double flux_area(int d, int q1) const {
    const double r = radius(d, q1);
    double a = 1;
    for (int e = 0; e < 3; ++e)
      if (e != d) a *= step_length(e, r);
    return a;
  }
  // Cartesian components of a vector with grid components v (theta, r, z) at polar angle theta
  // given by (cos, sin); identity for the slab.
  Vec3 to_cartesian(const Vec3& v, double cs, double sn) const {
    if (!cylindrical()) return v;
    return {v[1] * cs - v[0] * sn, v[1] * sn + v[0] * cs, v[2]};
  }
  Vec3 to_grid(const Vec3& v, double cs, double sn) const {
    if (!cylindrical()) return v;
    return {-v[0] * sn + v[1] * cs, v[0] * cs + v[1] * sn, v[2]};
  }
  // Grid coordinates (theta, r, z) of a Cartesian point, theta wrapped into the grid's periodic
  // range; identity for the slab.
  Vec3 grid_coordinates(const Vec3& x) const {
    if (!cylindrical()) return x;
    double th = std::atan2(x[1], x[0]) - origin[0];
    const double L = length(0);
    th -= L * std::floor(th / L);
    return {origin[0] + th, std::hypot(x[0], x[1]), x[2]};
  }
};

// Staggered velocity and cell fields.
struct FaceFields {
  std::array<std::vector<double>, 3> c;
  void resize(const AirGrid& g, double value = 0) {
    for (int d = 0; d < 3; ++d) c[d].assign(g.n_faces(d), value);
  }
};

} // namespace airgrain
