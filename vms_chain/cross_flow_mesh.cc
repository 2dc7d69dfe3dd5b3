#include "vms_chain/cross_flow_mesh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <list>
#include <map>
#include <stdexcept>
#include <string>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_domain_with_polyline_features_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/refine_mesh_3.h>

#include <deal.II/grid/reference_cell.h>
#include <deal.II/grid/tria.h>
#include <deal.II/grid/tria_description.h>

namespace airgrain::chain {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point_3 = K::Point_3;
using Domain = CGAL::Mesh_domain_with_polyline_features_3<CGAL::Labeled_mesh_domain_3<K>>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr, Domain::Corner_index, Domain::Curve_index>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;
using P3 = std::array<double, 3>;

double norm(double x, double y, double z) {
  return std::sqrt(x * x + y * y + z * z);
}

// Signed distance to the surface of the solid owned by bead i: its sphere, and the halves of the
// necks to its neighbours (negative inside the solid).
double bead_solid_distance(const CrossFlowGeometry& g, std::size_t i, const P3& p) {
  const P3& c = g.centres[i];
  double s = norm(p[0] - c[0], p[1] - c[1], p[2] - c[2]) - g.bead_radius;
  if (g.neck_radius <= 0) return s;
  for (const std::size_t j : {i - 1, i + 1}) {
    if (j >= g.centres.size()) continue; // i - 1 wraps around for i = 0
    const P3& d = g.centres[j];
    const double ax = d[0] - c[0], ay = d[1] - c[1], az = d[2] - c[2], len = norm(ax, ay, az);
    const double ex = ax / len, ey = ay / len, ez = az / len;
    const double rx = p[0] - c[0], ry = p[1] - c[1], rz = p[2] - c[2];
    const double t = rx * ex + ry * ey + rz * ez; // along the axis from c
    const double radial = norm(rx - t * ex, ry - t * ey, rz - t * ez);
    // half neck: the axis segment t in [0, len/2] (the half next to bead i)
    const double axial = std::max(-t, t - 0.5 * len);
    s = std::min(s, std::max(radial - g.neck_radius, axial));
  }
  return s;
}

double solids_distance(const CrossFlowGeometry& g, const P3& p) {
  double s = 1e300;
  for (std::size_t i = 0; i < g.centres.size(); ++i) s = std::min(s, bead_solid_distance(g, i, p));
  return s;
}

double channel_level_set(const CrossFlowGeometry& g, const P3& p) {
  if (g.cylinder)
    return std::max({std::hypot(p[0], p[2]) - g.cylinder_radius, g.y_lo - p[1], p[1] - g.y_hi});
  return std::max(
      {g.x_lo - p[0], p[0] - g.x_hi, g.y_lo - p[1], p[1] - g.y_hi, g.z_lo - p[2], p[2] - g.z_hi});
}

// The local target size: h_bead on the beads, growing linearly with the distance to them.
struct SizeField {
  const CrossFlowGeometry* g;
  double scale;
  template <typename Index> K::FT operator()(const Point_3& p, const int, const Index&) const {
    const double s = solids_distance(*g, {p.x(), p.y(), p.z()});
    return scale * std::min(g->far_size, g->bead_size + g->growth * std::max(0.0, s));
  }
};

// A closed polyline of n chords on the circle of radius r about the axis e through c (e along x
// or y only).
std::vector<Point_3> circle(const P3& c, double r, int axis, int n) {
  std::vector<Point_3> pts;
  for (int k = 0; k <= n; ++k) {
    const double phi = 2 * M_PI * (k % n) / n, a = r * std::cos(phi), b = r * std::sin(phi);
    if (axis == 0)
      pts.emplace_back(c[0], c[1] + a, c[2] + b);
    else
      pts.emplace_back(c[0] + a, c[1], c[2] + b);
  }
  return pts;
}

// The 1D features that Mesh_3 protects: the channel's edges (its faces stay planar), on every
// bead a great circle (CGAL finds a surface component only where it has a seed; a protected
// curve on each bead gives one) and the creases where a neck meets its bead.
std::list<std::vector<Point_3>> feature_curves(const CrossFlowGeometry& g) {
  std::list<std::vector<Point_3>> lines;
  const std::size_t nb = g.centres.size();
  for (std::size_t i = 0; i < nb; ++i) {
    const P3& c = g.centres[i];
    const bool chain = nb > 1;
    // chain along x: the great circle in the plane x = c_x; a single bead: in the plane y = c_y
    lines.push_back(circle(c, g.bead_radius, chain ? 0 : 1, 128));
    if (g.neck_radius > 0 && chain) {
      const double off = std::sqrt(g.bead_radius * g.bead_radius - g.neck_radius * g.neck_radius);
      if (i > 0) lines.push_back(circle({c[0] - off, c[1], c[2]}, g.neck_radius, 0, 64));
      if (i + 1 < nb) lines.push_back(circle({c[0] + off, c[1], c[2]}, g.neck_radius, 0, 64));
    }
  }
  if (g.cylinder) {
    for (const double y : {g.y_lo, g.y_hi})
      lines.push_back(circle({0, y, 0}, g.cylinder_radius, 1, 256));
    return lines;
  }
  const double x[2] = {g.x_lo, g.x_hi}, y[2] = {g.y_lo, g.y_hi}, z[2] = {g.z_lo, g.z_hi};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      lines.push_back({Point_3(x[0], y[a], z[b]), Point_3(x[1], y[a], z[b])});
      lines.push_back({Point_3(x[a], y[0], z[b]), Point_3(x[a], y[1], z[b])});
      lines.push_back({Point_3(x[a], y[b], z[0]), Point_3(x[a], y[b], z[1])});
    }
  return lines;
}

// The boundary id of a boundary face with centroid p: the nearest of the channel's planes (or the
// mantle) and the beads' solids.
unsigned classify(const CrossFlowGeometry& g, const P3& p) {
  unsigned id = cross_flow_inlet;
  double best = std::abs(p[1] - g.y_lo);
  auto take = [&](double d, unsigned which) {
    if (d < best) best = d, id = which;
  };
  take(std::abs(p[1] - g.y_hi), cross_flow_outlet);
  if (g.cylinder) {
    take(std::abs(std::hypot(p[0], p[2]) - g.cylinder_radius), cross_flow_side_wall);
  } else {
    take(std::min(std::abs(p[2] - g.z_lo), std::abs(p[2] - g.z_hi)), cross_flow_side_wall);
    take(std::min(std::abs(p[0] - g.x_lo), std::abs(p[0] - g.x_hi)), cross_flow_end_wall);
  }
  for (std::size_t i = 0; i < g.centres.size(); ++i)
    take(std::abs(bead_solid_distance(g, i, p)), unsigned(i));
  return id;
}

void check_geometry(const CrossFlowGeometry& g) {
  if (g.centres.empty()) throw std::runtime_error("cross-flow mesh: no beads");
  if (!(g.bead_radius > 0) || !(g.bead_size > 0) || !(g.far_size >= g.bead_size))
    throw std::runtime_error("cross-flow mesh: need bead radius > 0 and 0 < bead size <= far size");
  if (g.neck_radius >= g.bead_radius)
    throw std::runtime_error("cross-flow mesh: the neck radius must be below the bead radius");
  for (const P3& c : g.centres)
    if (g.centres.size() > 1 && (c[1] != g.centres[0][1] || c[2] != g.centres[0][2]))
      throw std::runtime_error("cross-flow mesh: the beads of a chain must lie on a line along x");
  for (const P3& c : g.centres) {
    // the bead must lie inside the channel with a gap of at least one bead cell
    const double inside = -channel_level_set(g, c);
    if (!(inside > g.bead_radius + g.bead_size))
      throw std::runtime_error("cross-flow mesh: a bead at (" + std::to_string(c[0]) + ", " +
                               std::to_string(c[1]) + ", " + std::to_string(c[2]) +
                               ") touches or crosses the channel boundary");
  }
}

} // namespace

double cross_flow_level_set(const CrossFlowGeometry& g, const std::array<double, 3>& p) {
  return std::max(channel_level_set(g, p), -solids_distance(g, p));
}

CrossFlowMeshInfo make_cross_flow_mesh(const CrossFlowGeometry& g,
                                       dealii::Triangulation<3, 3>& tria) {
  const auto t0 = std::chrono::steady_clock::now();
  check_geometry(g);
  // Bounding sphere of the channel (CGAL looks for the surface inside it).
  const double cx = g.cylinder ? 0 : 0.5 * (g.x_lo + g.x_hi), cy = 0.5 * (g.y_lo + g.y_hi),
               cz = g.cylinder ? 0 : 0.5 * (g.z_lo + g.z_hi);
  const double half = g.cylinder ? norm(g.cylinder_radius, 0.5 * (g.y_hi - g.y_lo), 0)
                                 : 0.5 * norm(g.x_hi - g.x_lo, g.y_hi - g.y_lo, g.z_hi - g.z_lo);
  const double r_bound = 1.05 * half;
  std::function<double(const Point_3&)> f = [&g](const Point_3& p) {
    return cross_flow_level_set(g, {p.x(), p.y(), p.z()});
  };
  namespace params = CGAL::parameters;
  Domain domain = Domain::create_implicit_mesh_domain(
      f, K::Sphere_3(Point_3(cx, cy, cz), r_bound * r_bound),
      params::relative_error_bound = 1e-7); // surface points located to 1e-7 of the sphere radius
  const auto edges = feature_curves(g);
  domain.add_features(edges.begin(), edges.end());

  const SizeField size{&g, 1.0}, distance{&g, g.surface_error};
  // facet_angle 25 deg and radius-edge ratio 2.5: the usual quality bounds of Mesh_3 (the
  // Delaunay refinement terminates for angle <= 30 deg and ratio >= 2); exude removes slivers.
  Criteria criteria(params::edge_size = size, params::facet_angle = 25, params::facet_size = size,
                    params::facet_distance = distance, params::cell_radius_edge_ratio = 2.5,
                    params::cell_size = size);
  // Mesh_3 with protected features seeds its surface only from the features; a bead surface is
  // found only where a Voronoi edge crosses it, and can be missed entirely. So: protect the
  // features, seed every bead with points on its exposed surface (as Mesh_3's own initial points,
  // dimension 2), then refine.
  C3t3 c3t3;
  CGAL::Mesh_3::internal::init_c3t3_with_features(c3t3, domain, criteria);
  const auto cwp = c3t3.triangulation().geom_traits().construct_weighted_point_3_object();
  const Domain::Index patch =
      domain.index_from_surface_patch_index(Domain::Surface_patch_index(0, 1));
  const int n_seed = 60; // Fibonacci points on each sphere
  for (const P3& c : g.centres)
    for (int k = 0; k < n_seed; ++k) {
      const double zc = 1 - (2 * k + 1.0) / n_seed, rc = std::sqrt(1 - zc * zc);
      const double phi = k * M_PI * (3 - std::sqrt(5.0));
      const P3 p{c[0] + g.bead_radius * rc * std::cos(phi),
                 c[1] + g.bead_radius * rc * std::sin(phi), c[2] + g.bead_radius * zc};
      // only on the exposed surface (not inside a neighbour or neck, not near a crease)
      if (std::abs(cross_flow_level_set(g, p)) > 1e-9 * g.bead_radius) continue;
      if (solids_distance(g, p) < 0 || -channel_level_set(g, p) <= 0) continue;
      const auto v = c3t3.triangulation().insert(cwp(Point_3(p[0], p[1], p[2])));
      if (v != C3t3::Vertex_handle()) { // null when hidden by a protecting ball
        c3t3.set_dimension(v, 2);
        c3t3.set_index(v, patch);
      }
    }
  // exudation without a time limit (0): a time limit would make the mesh, and so every figure,
  // depend on the machine's load
  CGAL::refine_mesh_3(c3t3, domain, criteria, params::no_reset_c3t3(), params::no_perturb(),
                      params::exude(params::time_limit = 0, params::sliver_bound = 10));

  // deal.II triangulation: the vertices used by the cells of the complex, positively oriented
  // tetrahedra (det[v1 - v0, v2 - v0, v3 - v0] > 0, deal.II's reference tetrahedron).
  std::map<C3t3::Vertex_handle, unsigned> index;
  std::vector<dealii::Point<3>> vertices;
  std::vector<dealii::CellData<3>> cells;
  double min_volume = 1e300;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    dealii::CellData<3> cell(4);
    dealii::Point<3> x[4];
    for (int k = 0; k < 4; ++k) {
      const auto v = c->vertex(k);
      auto it = index.find(v);
      if (it == index.end()) {
        it = index.emplace(v, unsigned(vertices.size())).first;
        const auto& p = v->point();
        vertices.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()),
                              CGAL::to_double(p.z()));
      }
      cell.vertices[k] = it->second;
      x[k] = vertices[it->second];
    }
    const dealii::Tensor<1, 3> a = x[1] - x[0], b = x[2] - x[0], e = x[3] - x[0];
    const double det = a * dealii::cross_product_3d(b, e);
    if (det < 0) std::swap(cell.vertices[2], cell.vertices[3]);
    min_volume = std::min(min_volume, std::abs(det) / 6);
    cells.push_back(cell);
  }
  if (cells.empty()) throw std::runtime_error("cross-flow mesh: CGAL produced no tetrahedra");
  tria.create_triangulation(vertices, cells, dealii::SubCellData());
  CrossFlowMeshInfo info;
  for (const auto& cell : tria.active_cell_iterators())
    for (const unsigned fi : cell->face_indices())
      if (cell->face(fi)->at_boundary()) {
        const dealii::Point<3> c = cell->face(fi)->center();
        const unsigned id = classify(g, {c[0], c[1], c[2]});
        cell->face(fi)->set_boundary_id(dealii::types::boundary_id(id));
        if (id < g.centres.size()) ++info.n_bead_faces;
      }
  info.n_cells = tria.n_active_cells();
  info.n_vertices = tria.n_vertices();
  info.min_volume = min_volume;
  info.mesh_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return info;
}

} // namespace airgrain::chain
