#pragma once
// The mesh of the air around a chain of overlapping beads for the 3D cross-flow solve
// (DESIGN.md §3.6: "CGAL meshes the region around the spheres"). CGAL Mesh_3 meshes the implicit
// domain
//   Omega = channel \ (union of the beads and of the solid necks between neighbours)
// into tetrahedra, refined near the beads (edge length h_bead on their surface, growing linearly
// with the distance to the nearest bead up to h_far), with the channel's edges protected as 1D
// features so that its faces stay planar. The tetrahedra become a deal.II Triangulation<3> of
// simplices (FE_SimplexP, QGaussSimplex, MappingFE).
//
// The channel is either a box [x_lo, x_hi] x [y_lo, y_hi] x [z_lo, z_hi] (the chain along x, the
// flow along +y) or, for the drag validation, a circular cylinder of radius R_c about the y axis,
// y in [y_lo, y_hi]. Each neck is a solid cylinder of radius r_neck on the segment joining two
// neighbouring centres (it fills the cusp of the contact, as in the axisymmetric model of
// vms_chain/axisymmetric_flow.h; 0 when the beads do not touch).
//
// Boundary ids: bead i (0-based) has id i on its sphere and on the half of each neck next to it;
// the inlet plane y = y_lo, the outlet y = y_hi, the side walls z = z_lo, z_hi (the cylinder's
// mantle in the cylinder channel) and the end walls x = x_lo, x_hi have the ids below.
#include <array>
#include <vector>

namespace dealii {
template <int dim, int spacedim> class Triangulation;
}

namespace airgrain::chain {

enum CrossFlowBoundary : unsigned {
  cross_flow_inlet = 200,
  cross_flow_outlet = 201,
  cross_flow_side_wall = 202, // z = z_lo, z_hi (box) or the mantle (cylinder)
  cross_flow_end_wall = 203   // x = x_lo, x_hi (box)
};

struct CrossFlowGeometry {
  bool cylinder = false; // false: box channel; true: cylinder about the y axis
  double x_lo = -1, x_hi = 1, y_lo = -1, y_hi = 1, z_lo = -1, z_hi = 1; // box [m]
  double cylinder_radius = 1;                                           // cylinder [m]
  std::vector<std::array<double, 3>> centres;                           // bead centres [m]
  double bead_radius = 0.1;
  double neck_radius = 0; // solid necks between consecutive centres (0: none)
  // Mesh sizes [m]: target edge length on the beads, far away, and its growth per unit distance
  // from the nearest bead surface; facet_distance (the surface approximation error) is
  // `surface_error` times the local size.
  double bead_size = 0.02, far_size = 0.2, growth = 0.5, surface_error = 0.05;
};

struct CrossFlowMeshInfo {
  unsigned n_cells = 0, n_vertices = 0;
  unsigned n_bead_faces = 0; // boundary faces with a bead id
  double min_volume = 0;     // smallest tetrahedron volume [m^3]
  double mesh_seconds = 0;   // CGAL meshing + conversion
};

// Signed distance-like implicit function of the fluid domain: negative inside the air.
double cross_flow_level_set(const CrossFlowGeometry& g, const std::array<double, 3>& p);

// Meshes the air and fills `tria` (which must be empty). Throws std::runtime_error when the
// geometry is inconsistent (a bead crossing the channel boundary) or CGAL produces no cells.
CrossFlowMeshInfo make_cross_flow_mesh(const CrossFlowGeometry& g,
                                       dealii::Triangulation<3, 3>& tria);

} // namespace airgrain::chain
