#include "vms_chain/chain_3d.h"
#include "vms_chain/curvature_cg.h"
#include "vms_chain/elastic_cg.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>

#include "vms_chain/hertz.h"
#include "vms_chain/lowest_mode.h"
#include "vms_chain/replicated_operator.h"
#include "vms_chain/sphere_traction.h"
#include "vms_chain/tied_operator.h"

namespace airgrain::chain {

using namespace dealii;

namespace {

constexpr types::boundary_id surface_id = 0, symmetry_id = 1;

SymmetricTensor<2, 3> stress_of(const SymmetricTensor<2, 3>& eps, double lambda, double mu) {
  return lambda * trace(eps) * unit_symmetric_tensor<3>() + 2 * mu * eps;
}
double von_mises(const SymmetricTensor<2, 3>& s) {
  const SymmetricTensor<2, 3> d = deviator(s);
  return std::sqrt(1.5 * scalar_product(d, d));
}

class StressPostprocessor : public DataPostprocessor<3> {
public:
  StressPostprocessor(double lambda, double mu) : lambda_(lambda), mu_(mu) {}
  void evaluate_vector_field(const DataPostprocessorInputs::Vector<3>& in,
                             std::vector<Vector<double>>& out) const override {
    for (unsigned q = 0; q < in.solution_values.size(); ++q) {
      Tensor<2, 3> g;
      for (unsigned c = 0; c < 3; ++c) g[c] = in.solution_gradients[q][c];
      const SymmetricTensor<2, 3> s = stress_of(symmetrize(g), lambda_, mu_);
      out[q](0) = s[0][0];
      out[q](1) = s[0][1];
      out[q](2) = von_mises(s);
    }
  }
  std::vector<std::string> get_names() const override {
    return {"sigma_xx", "tau_xy", "von_mises"};
  }
  UpdateFlags get_needed_update_flags() const override { return update_gradients; }

private:
  double lambda_, mu_;
};

// Hertz separation of two spheres just outside a contact of radius a (Johnson 1985,
// Eq. (3.42b) for both bodies, with delta = a^2 / R* and p0 = 2 a E* / (pi R*)):
//   h(r) = (1/R*) [ r^2/2 - a^2 + ((2 a^2 - r^2) asin(a/r) + a sqrt(r^2 - a^2)) / pi ],  r >= a.
double hertz_separation(double r, double a, double r_eff) {
  if (r <= a) return 0;
  return (0.5 * r * r - a * a +
          ((2 * a * a - r * r) * std::asin(a / r) + a * std::sqrt(r * r - a * a)) / M_PI) /
         r_eff;
}
// The a in (0, r) with h(r; a) = g (h decreases monotonically in a).
double contact_radius_from_gap(double r, double g, double r_eff) {
  double lo = 0, hi = r;
  for (int it = 0; it < 80; ++it) {
    const double m = 0.5 * (lo + hi);
    (hertz_separation(r, m, r_eff) > g ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

struct Node {
  types::global_dof_index d[3];
  Point<3> p;
};

enum class PairState : char { open, stick, slip };
// one (sub)step of the march's active set: settled, not settled in the iterations allowed, run
// away (Chain3dMarchSettings::max_step_cuts), or a linear solve failed
enum class StepOutcome { settled, unsettled, runaway, solver_failed };

struct ContactPair {
  unsigned contact; // between beads contact and contact + 1; walls: N - 1 (-x end), N (+x end)
  Node a, b;        // a on bead k (x > mid-plane side), b its mirror on bead k+1
  // a wall pair has one node: the wall at the -x end stands in for a (bead 0's node is b), the
  // wall at the +x end for b (bead N-1's node is a); the wall's displacement is (0, shift, 0) at
  // +x and 0 at -x
  bool has_a = true, has_b = true;
  double g0 = 0, r = 0, area = 0; // area: lumped nodal area of the bead node b (a for +x walls)
  double ref_y = 0, ref_z = 0;    // relative tangential displacement of the reference state
  PairState state = PairState::open;
  // lambda, tau: the contact force on the b side (on the bead for either wall: lambda; tau on the
  // bead is -tau at the +x wall)
  double lambda = 0, tau = 0, slip_force = 0;
  // the z components (Chain3dSettings::friction_cone; 0 otherwise and on the symmetry plane)
  double tau_z = 0, slip_force_z = 0;
  // the z component of the contact force on b in every friction model (the march's release of an
  // opening pair; about 0 for the normal prestress of identical beads, by their mirror symmetry)
  double reaction_z = 0;
  bool wall() const { return !(has_a && has_b); }
  const Node& bead_node() const { return has_b ? b : a; }
};

// LOBPCG's first guesses for the k lowest modes of (K + K_G, M) (lowest_mode.h): CG's direction
// of negative curvature, then T r_j for vectors r_j with entries uniform in [-1, 1] from a fixed
// seed (the same on every MPI rank; smooth after the AMG V-cycle T). Not the air load, T f: it
// has the load's symmetry, as CG's direction has, and the modes of the other symmetry (the S of
// docs/chain.md Sec. 8i) then come in by rounding only (a block of two from the two had not
// converged in 5 000 iterations on the 7-bead chain; CG's direction and one T r took 3 042).
// lowest_modes zeroes their constrained entries.
//
// The block holds two more than the modes wanted: with them one mode of the 7-bead chain (h =
// a/1.5) took 179 iterations in a block of three, 646 alone, and two 116 in a block of four,
// 3 042 in a block of two (docs/chain.md Sec. 8j).
constexpr unsigned unstable_mode_guards = 2;
template <typename Preconditioner>
std::vector<Vector<double>> unstable_mode_guesses(const Vector<double>& cg_direction,
                                                  const Preconditioner& t, unsigned k) {
  std::vector<Vector<double>> x{cg_direction};
  std::mt19937 rng(20261225);
  std::uniform_real_distribution<double> u(-1, 1);
  Vector<double> r(cg_direction.size());
  while (x.size() < k) {
    for (auto& e : r) e = u(rng);
    Vector<double> tr(r.size());
    t.vmult(tr, r);
    x.push_back(std::move(tr));
  }
  return x;
}

} // namespace

struct Chain3dModel::Impl {
  Chain3dSettings s;
  Chain3dResult res;
  // MPI (header): the ranks sharing the linear solves, this one, and the dofs it owns
  MPI_Comm comm;
  unsigned n_ranks = 1, rank = 0;
  IndexSet owned;
  std::vector<IndexSet> owned_per_rank;    // n_ranks > 1: the dofs of every rank
  std::unique_ptr<ReplicatedVectors> rows; // the replicated vectors' copies to and from `owned`
  double lambda_lame = 0, mu_lame = 0, a_hertz = 0, h_target = 0, spacing = 0;
  Triangulation<3> tria;
  FESystem<3> fe;
  MappingQ<3> mapping;
  DoFHandler<3> dof;
  std::vector<unsigned> dof_bead, dof_component;
  std::vector<double> bead_pressure; // Delta p_k of Chain3dSettings::bead_air_force (else empty)
  // Chain3dSettings::bead_air_traction at the surface quadrature points of this rank's bead
  // faces, keyed by (active cell index, face), the uniform correction included (else empty)
  std::map<std::pair<unsigned, unsigned>, std::vector<Tensor<1, 3>>> face_traction;
  unsigned component_of(types::global_dof_index d) const { return dof_component[d]; }
  std::map<types::global_dof_index, Point<3>> support;
  std::vector<ContactPair> pairs;
  std::vector<std::array<types::global_dof_index, 2>> centre_dofs;
  Vector<double> solution;
  bool built = false;
  // the prestressed state of solve_normal: displacement, pair states and forces (the march's
  // reference, chain_3d_dynamics.h)
  Vector<double> prestress_solution;
  std::vector<PairState> prestress_state;
  std::vector<double> prestress_lambda, prestress_tau, prestress_tau_z;
  bool prestressed = false;
  double rotation = 0;   // relative rotation theta_rel of the clamped end hemispheres [rad]
  double wall_shift = 0; // y displacement of the wall at the +x end in the present solve [m]
  std::vector<double> contact_x; // the contact points (x, 0, 0): mid-planes, then the walls
  bool walls() const { return s.supports == EndSupport3d::walls; }

  Impl(const Chain3dSettings& st, MPI_Comm communicator)
      : s(st), comm(communicator), n_ranks(Utilities::MPI::n_mpi_processes(communicator)),
        rank(Utilities::MPI::this_mpi_process(communicator)), fe(FE_Q<3>(st.degree), 3),
        mapping(st.degree) {
    res.mpi_ranks = n_ranks;
    if (s.n_beads < (walls() ? 1u : 2u) || s.n_beads > 64)
      throw std::invalid_argument("Chain3dModel: n_beads must be in [2, 64] (clamped ends) or [1, "
                                  "64] (walls)");
    if (walls() && !(s.wall_friction >= 0))
      throw std::invalid_argument("Chain3dModel: wall_friction must be >= 0");
    if (walls() && s.wall_friction == 0 && s.air_pressure != 0)
      throw std::invalid_argument("Chain3dModel: an air load between frictionless walls has "
                                  "nothing to hold the chain (wall_friction > 0 needed)");
    if (!(s.radius > 0) || !(s.youngs_modulus > 0) || !(s.poisson_ratio > -1) ||
        !(s.poisson_ratio < 0.5))
      throw std::invalid_argument("Chain3dModel: R, E > 0 and -1 < nu < 0.5 needed");
    if (s.degree < 1 || s.degree > 2)
      throw std::invalid_argument("Chain3dModel: degree must be 1 or 2");
    if (!(s.friction >= 0)) throw std::invalid_argument("Chain3dModel: friction must be >= 0");
    if (s.friction == 0 && s.n_beads > 2)
      throw std::invalid_argument("Chain3dModel: frictionless contact needs n_beads = 2 (the inner "
                                  "beads of a frictionless straight chain are a mechanism)");
    if (s.air_pressure != 0 && s.friction == 0)
      throw std::invalid_argument("Chain3dModel: an air load needs friction > 0");
    if (!s.bead_air_force.empty() && s.bead_air_force.size() != s.n_beads)
      throw std::invalid_argument("Chain3dModel: bead_air_force needs one entry per bead");
    for (const double f : s.bead_air_force)
      if (!std::isfinite(f))
        throw std::invalid_argument("Chain3dModel: bead_air_force must be finite");
    if (!s.bead_air_traction.empty()) {
      if (!s.bead_air_force.empty())
        throw std::invalid_argument("Chain3dModel: bead_air_traction or bead_air_force, not both");
      if (s.bead_air_traction.size() != s.n_beads)
        throw std::invalid_argument("Chain3dModel: bead_air_traction needs one entry per bead");
      for (const auto& b : s.bead_air_traction) {
        SphereTraction check(b.direction, b.traction, false); // throws for bad samples
        if (!std::isfinite(b.force[0]) || !std::isfinite(b.force[1]))
          throw std::invalid_argument("Chain3dModel: bead_air_traction's force must be finite");
      }
    }
    lambda_lame =
        s.youngs_modulus * s.poisson_ratio / ((1 + s.poisson_ratio) * (1 - 2 * s.poisson_ratio));
    mu_lame = s.youngs_modulus / (2 * (1 + s.poisson_ratio));
    const HertzContactPair hz =
        HertzContactPair::equal_spheres(s.radius, s.youngs_modulus, s.poisson_ratio);
    a_hertz = hz.contact_radius(s.overlap);
    if (!(s.overlap > 0) || !(a_hertz < 0.3 * s.radius))
      throw std::invalid_argument("Chain3dModel: overlap must give 0 < a_Hertz < 0.3 R");
    if (!(s.cells_per_contact_radius >= 1) || !(s.zone_radius >= 0.5))
      throw std::invalid_argument("Chain3dModel: cells_per_contact_radius >= 1, zone >= 0.5");
    h_target = a_hertz / s.cells_per_contact_radius;
    spacing = 2 * s.radius - s.overlap;
    for (unsigned k = 0; k + 1 < s.n_beads; ++k) contact_x.push_back(mid_plane(k));
    // the walls at delta/2 from the end beads: the mid-planes of the beads -1 and N that would
    // continue the chain
    if (walls()) {
      contact_x.push_back(centre(0) - 0.5 * spacing);
      contact_x.push_back(centre(s.n_beads - 1) + 0.5 * spacing);
    }
  }

  double centre(unsigned k) const { return k * spacing; }
  double mid_plane(unsigned k) const { return centre(k) + 0.5 * spacing; }

  double distance_to_contacts(const Point<3>& p) const {
    double d = std::numeric_limits<double>::max();
    for (const double x : contact_x) d = std::min(d, p.distance(Point<3>(x, 0, 0)));
    return d;
  }

  void make_mesh() {
    std::vector<Triangulation<3>> beads(s.n_beads);
    std::vector<const Triangulation<3>*> ptrs;
    for (unsigned k = 0; k < s.n_beads; ++k) {
      GridGenerator::half_hyper_ball(beads[k], Point<3>(), s.radius);
      // the cut plane x = 0 of half_hyper_ball becomes z = 0: the rotation (x,y,z) -> (y,z,x)
      GridTools::transform(
          [&](const Point<3>& p) { return Point<3>(p[1] + centre(k), p[2], p[0]); }, beads[k]);
      for (auto& cell : beads[k].active_cell_iterators()) cell->set_material_id(k);
      ptrs.push_back(&beads[k]);
    }
    GridGenerator::merge_triangulations(ptrs, tria, 1e-12 * s.radius, false);
    tria.set_all_manifold_ids(numbers::flat_manifold_id);
    const double tol = 1e-9 * s.radius;
    for (auto& cell : tria.active_cell_iterators())
      for (const unsigned f : cell->face_indices())
        if (cell->face(f)->at_boundary()) {
          if (std::abs(cell->face(f)->center()[2]) < tol)
            cell->face(f)->set_boundary_id(symmetry_id);
          else {
            cell->face(f)->set_boundary_id(surface_id);
            cell->face(f)->set_all_manifold_ids(cell->material_id());
          }
        }
    for (unsigned k = 0; k < s.n_beads; ++k)
      tria.set_manifold(k, SphericalManifold<3>(Point<3>(centre(k), 0, 0)));
    tria.refine_global(1);
    // Refinement toward every contact point, mirror-symmetric about each mid-plane: the target
    // cell edge is h_target within zone_radius a_Hertz and grows linearly with the distance d
    // beyond it, h <= h_target d / (zone_radius a_Hertz).
    const double r0 = s.zone_radius * a_hertz;
    for (unsigned pass = 0; pass < 40; ++pass) {
      bool any = false;
      for (auto& cell : tria.active_cell_iterators()) {
        const double h = cell->diameter() / std::sqrt(3.0);
        const double d =
            std::max(0.0, distance_to_contacts(cell->center()) - 0.5 * cell->diameter());
        if (h > 1.01 * h_target * std::max(1.0, d / r0)) {
          cell->set_refine_flag();
          any = true;
        }
      }
      if (!any) break;
      tria.execute_coarsening_and_refinement();
    }
  }

  void build() {
    make_mesh();
    // MPI (header): the cells in n_ranks parts, the dofs numbered part by part
    if (n_ranks > 1) GridTools::partition_triangulation_zorder(n_ranks, tria);
    dof.reinit(tria);
    dof.distribute_dofs(fe);
    if (n_ranks > 1) {
      DoFRenumbering::subdomain_wise(dof);
      owned_per_rank = DoFTools::locally_owned_dofs_per_subdomain(dof);
      owned = owned_per_rank.at(rank);
    } else
      owned = complete_index_set(dof.n_dofs());
    rows = std::make_unique<ReplicatedVectors>(owned, comm);
    make_hanging_vertices_consistent();
    res.n_dofs = dof.n_dofs();
    res.n_cells = tria.n_active_cells();
    res.contact_cell_size = std::numeric_limits<double>::max();
    for (const auto& cell : tria.active_cell_iterators())
      if (distance_to_contacts(cell->center()) < cell->diameter())
        res.contact_cell_size = std::min(res.contact_cell_size, cell->diameter() / std::sqrt(3.0));
    DoFTools::map_dofs_to_support_points(mapping, dof, support);
    dof_bead.assign(dof.n_dofs(), 0);
    dof_component.assign(dof.n_dofs(), 0);
    std::vector<types::global_dof_index> idx(fe.n_dofs_per_cell());
    for (const auto& cell : dof.active_cell_iterators()) {
      cell->get_dof_indices(idx);
      for (unsigned i = 0; i < idx.size(); ++i) {
        dof_bead[idx[i]] = cell->material_id();
        dof_component[idx[i]] = fe.system_to_component_index(i).first;
      }
    }
    find_pairs();
    if (!s.bead_air_force.empty()) set_bead_pressures();
    if (!s.bead_air_traction.empty()) set_bead_tractions();
    // the bead centres are vertices of the half_hyper_ball (on the symmetry plane)
    centre_dofs.assign(s.n_beads, {numbers::invalid_dof_index, numbers::invalid_dof_index});
    for (const auto& [d, p] : support) {
      const unsigned k = dof_bead[d];
      if (p.distance(Point<3>(centre(k), 0, 0)) < 1e-9 * s.radius) {
        const unsigned comp = component_of(d);
        if (comp < 2) centre_dofs[k][comp] = d;
      }
    }
    built = true;
  }

  // Q1 on the curved bead surface: a hanging vertex was placed on the sphere (its manifold), while
  // its displacement is constrained to the weighted average of its parents' (the hanging-node
  // constraint). A rigid rotation, linear in the position, is then not in the constrained FE
  // space: rotating a bead strains the cells at every hanging surface vertex by about
  // theta h / (8 R) (the sagitta of the parent edge over its length): a spurious rotational
  // spring of each bead to the ground, 190 times the contacts' rolling stiffness on the 11-bead
  // chain at h = a/3 (docs/chain.md Sec. 8b). Each hanging vertex is therefore moved to the same
  // weighted average of its masters' positions (at most the sagitta h^2 / (8 R) inward; the
  // contact pairs have no hanging nodes); the constrained space then holds every rigid motion
  // exactly (isoparametric Q1). Q2 (MappingQ2 from the manifold) is left as it is.
  void make_hanging_vertices_consistent() {
    if (s.degree != 1) return;
    AffineConstraints<double> hanging;
    DoFTools::make_hanging_node_constraints(dof, hanging);
    hanging.close();
    const unsigned invalid = numbers::invalid_unsigned_int;
    std::vector<unsigned> vertex_of(dof.n_dofs(), invalid);
    for (const auto& cell : dof.active_cell_iterators())
      for (const unsigned v : cell->vertex_indices())
        vertex_of[cell->vertex_dof_index(v, 0)] = cell->vertex_index(v);
    const std::vector<Point<3>>& old_vertices = tria.get_vertices();
    std::map<unsigned, Point<3>> moved;
    for (types::global_dof_index d = 0; d < dof.n_dofs(); ++d) {
      if (vertex_of[d] == invalid || !hanging.is_constrained(d)) continue;
      Point<3> p;
      for (const auto& [master, weight] : *hanging.get_constraint_entries(d))
        p += weight * old_vertices.at(vertex_of.at(master));
      moved[vertex_of[d]] = p;
    }
    for (const auto& cell : tria.active_cell_iterators())
      for (const unsigned v : cell->vertex_indices())
        if (const auto it = moved.find(cell->vertex_index(v)); it != moved.end())
          cell->vertex(v) = it->second;
  }

  // bead_pressure[k] = F_k / A_k, A_k = int -n_y dA over bead k's lower half (both halves of the
  // model, on the discrete surface and with the quadrature of the load), so that the assembled
  // load on bead k is F_k = Chain3dSettings::bead_air_force[k] exactly
  void set_bead_pressures() {
    std::vector<double> area(s.n_beads, 0.0);
    const QGauss<2> fquad(s.degree + 1);
    FEFaceValues<3> ffv(mapping, fe, fquad, update_normal_vectors | update_JxW_values);
    for (const auto& cell : dof.active_cell_iterators()) {
      if (n_ranks > 1 && cell->subdomain_id() != rank) continue;
      for (const unsigned f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == surface_id &&
            cell->face(f)->center()[1] < 0) {
          ffv.reinit(cell, f);
          for (unsigned q = 0; q < fquad.size(); ++q)
            area[cell->material_id()] += -2 * ffv.normal_vector(q)[1] * ffv.JxW(q);
        }
    }
    if (n_ranks > 1) Utilities::MPI::sum(area, comm, area);
    bead_pressure.resize(s.n_beads);
    for (unsigned k = 0; k < s.n_beads; ++k) bead_pressure[k] = s.bead_air_force[k] / area[k];
  }

  // face_traction from Chain3dSettings::bead_air_traction (header): at each surface quadrature
  // point of bead k the samples' inverse-distance interpolation in direction from the centre,
  // mirrored through z = 0 (vms_chain/sphere_traction.h), then
  //   t += (F_k - int t dA) / S_k on the whole bead (S_k its discrete surface area, both halves),
  // so that the load's net force on the discrete surface is the flow's F_k (x, y) exactly.
  void set_bead_tractions() {
    const unsigned nb = s.n_beads;
    std::vector<SphereTraction> field;
    for (const auto& b : s.bead_air_traction) field.emplace_back(b.direction, b.traction, true);
    const QGauss<2> fquad(s.degree + 1);
    FEFaceValues<3> ffv(mapping, fe, fquad, update_quadrature_points | update_JxW_values);
    std::vector<double> integral(3 * nb, 0.0); // x, y of int t dA, and S_k, per bead
    face_traction.clear();
    for (const auto& cell : dof.active_cell_iterators()) {
      if (n_ranks > 1 && cell->subdomain_id() != rank) continue;
      for (const unsigned f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == surface_id) {
          ffv.reinit(cell, f);
          const unsigned k = cell->material_id();
          std::vector<Tensor<1, 3>> t(fquad.size());
          for (unsigned q = 0; q < fquad.size(); ++q) {
            const Point<3> x = ffv.quadrature_point(q);
            const auto tq = field[k]({x[0] - centre(k), x[1], x[2]});
            t[q] = Tensor<1, 3>({tq[0], tq[1], tq[2]});
            // both halves of the model: x and y even in z
            integral[3 * k] += 2 * t[q][0] * ffv.JxW(q);
            integral[3 * k + 1] += 2 * t[q][1] * ffv.JxW(q);
            integral[3 * k + 2] += 2 * ffv.JxW(q);
          }
          face_traction[{cell->active_cell_index(), f}] = std::move(t);
        }
    }
    if (n_ranks > 1) Utilities::MPI::sum(integral, comm, integral);
    std::vector<Tensor<1, 3>> shift(nb);
    res.air_traction_correction.assign(nb, 0.0);
    res.air_traction_integral.assign(nb, {0.0, 0.0});
    for (unsigned k = 0; k < nb; ++k) {
      const auto& f = s.bead_air_traction[k].force;
      const double area = integral[3 * k + 2];
      shift[k] =
          Tensor<1, 3>({(f[0] - integral[3 * k]) / area, (f[1] - integral[3 * k + 1]) / area, 0});
      res.air_traction_integral[k] = {integral[3 * k], integral[3 * k + 1]};
      res.air_traction_correction[k] =
          shift[k].norm() * area / std::max(std::hypot(f[0], f[1]), 1e-300);
    }
    for (const auto& cell : dof.active_cell_iterators())
      for (const unsigned f : cell->face_indices())
        if (const auto it = face_traction.find({cell->active_cell_index(), f});
            it != face_traction.end())
          for (Tensor<1, 3>& t : it->second) t += shift[cell->material_id()];
  }

  // Surface nodes near each contact and their mirror images on the neighbour.
  void find_pairs() {
    AffineConstraints<double> hanging;
    DoFTools::make_hanging_node_constraints(dof, hanging);
    hanging.close();
    const IndexSet surface = DoFTools::extract_boundary_dofs(dof, ComponentMask(), {surface_id});
    const double r_cand = std::max(s.candidate_radius * a_hertz, a_hertz + 4 * h_target);
    // nodes by (bead, side): side +1 near the +x pole, -1 near the -x pole
    std::map<types::global_dof_index, Node> nodes_plus, nodes_minus;
    std::vector<types::global_dof_index> idx(fe.n_dofs_per_cell());
    const unsigned n_base = fe.base_element(0).n_dofs_per_cell();
    for (const auto& cell : dof.active_cell_iterators()) {
      if (!cell->at_boundary()) continue;
      cell->get_dof_indices(idx);
      for (unsigned b = 0; b < n_base; ++b) {
        Node n;
        for (unsigned c = 0; c < 3; ++c) n.d[c] = idx[fe.component_to_system_index(c, b)];
        if (!surface.is_element(n.d[0]) || hanging.is_constrained(n.d[0])) continue;
        n.p = support.at(n.d[0]);
        const double rr = std::hypot(n.p[1], n.p[2]);
        if (rr > r_cand) continue;
        const double xi = n.p[0] - centre(dof_bead[n.d[0]]);
        (xi > 0 ? nodes_plus : nodes_minus)[n.d[0]] = n;
      }
    }
    pairs.clear();
    const double tol = 1e-9 * s.radius;
    std::vector<const Node*> minus_list;
    for (const auto& [d, n] : nodes_minus) minus_list.push_back(&n);
    // the -x side's nodes sorted by (bead, y), so that a node's mirror image is found by
    // bisection (the candidates grow as the candidate radius squared)
    std::vector<const Node*> by_y = minus_list;
    const auto before = [&](const Node* n, unsigned bead, double y) {
      const unsigned b = dof_bead[n->d[0]];
      return b != bead ? b < bead : n->p[1] < y;
    };
    std::sort(by_y.begin(), by_y.end(),
              [&](const Node* l, const Node* r) { return before(l, dof_bead[r->d[0]], r->p[1]); });
    for (const auto& [d, na] : nodes_plus) {
      const unsigned k = dof_bead[na.d[0]];
      if (k + 1 >= s.n_beads) {
        // the wall at the +x end: g = x_w - (x_a + u_a,x) = g0 - u_a,x
        if (walls()) {
          ContactPair cp;
          cp.contact = s.n_beads;
          cp.a = na;
          cp.has_b = false;
          cp.g0 = contact_x.back() - na.p[0];
          cp.r = std::hypot(na.p[1], na.p[2]);
          pairs.push_back(cp);
        }
        continue;
      }
      const double xm = 2 * mid_plane(k) - na.p[0];
      const Node* match = nullptr;
      auto it = std::lower_bound(by_y.begin(), by_y.end(), na.p[1] - tol,
                                 [&](const Node* n, double y) { return before(n, k + 1, y); });
      for (; it != by_y.end() && dof_bead[(*it)->d[0]] == k + 1 && (*it)->p[1] < na.p[1] + tol;
           ++it)
        if (std::abs((*it)->p[0] - xm) < tol && std::abs((*it)->p[2] - na.p[2]) < tol) {
          match = *it;
          break;
        }
      if (!match)
        throw std::runtime_error("Chain3dModel: a contact node has no mirror image on the "
                                 "neighbour (the mesh is not mirror-symmetric)");
      ContactPair cp;
      cp.contact = k;
      cp.a = na;
      cp.b = *match;
      cp.g0 = match->p[0] - na.p[0];
      cp.r = std::hypot(na.p[1], na.p[2]);
      pairs.push_back(cp);
    }
    // the wall at the -x end: g = (x_b + u_b,x) - x_w = g0 + u_b,x
    if (walls())
      for (const Node* nb : minus_list)
        if (dof_bead[nb->d[0]] == 0) {
          ContactPair cp;
          cp.contact = s.n_beads - 1;
          cp.b = *nb;
          cp.has_a = false;
          cp.g0 = nb->p[0] - contact_x[s.n_beads - 1];
          cp.r = std::hypot(nb->p[1], nb->p[2]);
          pairs.push_back(cp);
        }
    res.n_pairs = pairs.size();
    // MPI: the pairs whose constraint b -> a couples the rows of two ranks
    res.pairs_across_ranks = 0;
    if (n_ranks > 1) {
      const auto owner = [&](types::global_dof_index d) {
        for (unsigned r = 0; r < owned_per_rank.size(); ++r)
          if (owned_per_rank[r].is_element(d)) return r;
        return unsigned(owned_per_rank.size());
      };
      for (const auto& p : pairs)
        if (!p.wall() && owner(p.a.d[0]) != owner(p.b.d[0])) ++res.pairs_across_ranks;
    }
    // lumped nodal area of the b nodes (a at the +x wall): int phi_b dA over the surface
    std::map<types::global_dof_index, std::size_t> pair_of_b;
    for (std::size_t i = 0; i < pairs.size(); ++i) pair_of_b[pairs[i].bead_node().d[0]] = i;
    const QGauss<2> fq(s.degree + 1);
    FEFaceValues<3> ffv(mapping, fe, fq, update_values | update_JxW_values);
    for (const auto& cell : dof.active_cell_iterators())
      for (const unsigned f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == surface_id &&
            distance_to_contacts(cell->face(f)->center()) < 2 * r_cand) {
          ffv.reinit(cell, f);
          cell->get_dof_indices(idx);
          for (unsigned i = 0; i < fe.n_dofs_per_cell(); ++i) {
            if (fe.system_to_component_index(i).first != 0) continue;
            const auto it = pair_of_b.find(idx[i]);
            if (it == pair_of_b.end()) continue;
            for (unsigned q = 0; q < fq.size(); ++q)
              pairs[it->second].area += ffv.shape_value(i, q) * ffv.JxW(q);
          }
        }
  }

  // Hanging nodes, the symmetry plane and the clamped outer hemispheres of the end beads (the
  // walls are contact pairs instead).
  void base_constraints(AffineConstraints<double>& c, double shift) const {
    c.clear();
    DoFTools::make_hanging_node_constraints(dof, c);
    const FEValuesExtractors::Scalar uz(2);
    VectorTools::interpolate_boundary_values(
        mapping, dof, symmetry_id, Functions::ZeroFunction<3>(3), c, fe.component_mask(uz));
    if (walls()) return;
    const IndexSet surface = DoFTools::extract_boundary_dofs(dof, ComponentMask(), {surface_id});
    std::vector<types::global_dof_index> idx(fe.n_dofs_per_cell());
    const unsigned last = s.n_beads - 1;
    for (const auto& cell : dof.active_cell_iterators()) {
      const unsigned k = cell->material_id();
      if (k != 0 && k != last) continue;
      cell->get_dof_indices(idx);
      for (unsigned i = 0; i < fe.n_dofs_per_cell(); ++i) {
        const auto d = idx[i];
        if (!surface.is_element(d) || c.is_constrained(d)) continue;
        const double xi = support.at(d)[0] - centre(k);
        const bool outer = (k == 0 && xi < 0) || (k == last && xi > 0);
        if (!outer) continue;
        const unsigned comp = fe.system_to_component_index(i).first;
        c.add_line(d);
        // a rigid rotation w e_z x (X - c_k) of the clamp, w = -/+ theta_rel/2:
        //   u_x = -w (Y - c_y), u_y = w (X - c_x)
        const double w = (k == 0 ? -0.5 : 0.5) * rotation;
        const Point<3>& pt = support.at(d);
        double u = 0;
        if (comp == 0) u = -w * pt[1];
        if (comp == 1) u = w * (pt[0] - centre(k)) + (k == last ? shift : 0.0);
        if (u != 0) c.set_inhomogeneity(d, u);
      }
    }
  }

  // The cell's elastic stiffness sigma(u) : eps(v) for the primitive vector element (deal.II
  // step-8), added to ke:
  //   K_ij = int lambda d_ci phi_i d_cj phi_j + mu (d_cj phi_i d_ci phi_j + delta_cicj grad
  //   phi_i . grad phi_j)
  void add_cell_stiffness(const FEValues<3>& fv, const std::vector<unsigned>& comp,
                          FullMatrix<double>& ke) const {
    const unsigned n = fe.n_dofs_per_cell();
    std::vector<Tensor<1, 3>> grad(n);
    for (unsigned q = 0; q < fv.n_quadrature_points; ++q) {
      const double w = fv.JxW(q);
      for (unsigned i = 0; i < n; ++i) grad[i] = fv.shape_grad(i, q);
      for (unsigned i = 0; i < n; ++i) {
        const unsigned ci = comp[i];
        for (unsigned j = 0; j <= i; ++j) {
          const unsigned cj = comp[j];
          double v = lambda_lame * grad[i][ci] * grad[j][cj] + mu_lame * grad[i][cj] * grad[j][ci];
          if (ci == cj) v += mu_lame * (grad[i] * grad[j]);
          const double add = v * w;
          ke(i, j) += add;
          if (j != i) ke(j, i) += add;
        }
      }
    }
  }

  // The cell's share of the air load, added to fe_rhs (and its y component, one half of the
  // model, to air_y).
  void add_cell_air_load(const DoFHandler<3>::active_cell_iterator& cell, FEFaceValues<3>& ffv,
                         Vector<double>& fe_rhs, double& air_y) const {
    if (!cell->at_boundary()) return;
    const unsigned n = fe.n_dofs_per_cell();
    const unsigned nq = ffv.n_quadrature_points;
    const FEValuesExtractors::Vector disp(0);
    // The air load: pressure Delta p_k on the lower half (y < 0) of bead k's surface,
    // traction t = -Delta p_k n (net Delta p_k pi R^2 along +y on bead k): Delta p, or the
    // pressure of Chain3dSettings::bead_air_force (bead_pressure)
    const double dp = bead_pressure.empty() ? s.air_pressure : bead_pressure[cell->material_id()];
    // or the flow's traction over the whole bead (Chain3dSettings::bead_air_traction)
    if (!face_traction.empty()) {
      for (const unsigned f : cell->face_indices()) {
        const auto it = face_traction.find({cell->active_cell_index(), f});
        if (it == face_traction.end()) continue;
        ffv.reinit(cell, f);
        for (unsigned q = 0; q < nq; ++q) {
          for (unsigned i = 0; i < n; ++i)
            fe_rhs(i) += (ffv[disp].value(i, q) * it->second[q]) * ffv.JxW(q);
          air_y += it->second[q][1] * ffv.JxW(q);
        }
      }
    } else if (dp != 0)
      for (const unsigned f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == surface_id &&
            cell->face(f)->center()[1] < 0) {
          ffv.reinit(cell, f);
          for (unsigned q = 0; q < nq; ++q) {
            for (unsigned i = 0; i < n; ++i)
              fe_rhs(i) += -dp * (ffv[disp].value(i, q) * ffv.normal_vector(q)) * ffv.JxW(q);
            air_y += -dp * ffv.normal_vector(q)[1] * ffv.JxW(q);
          }
        }
  }

  // air_force (if given): the applied air load along y on the whole chain, both halves [N]
  void assemble(const AffineConstraints<double>& c, TrilinosWrappers::SparseMatrix& k,
                Vector<double>& rhs, bool air_load, double* air_force = nullptr) const {
    double air_y = 0;
    DynamicSparsityPattern dsp(dof.n_dofs());
    if (n_ranks == 1) {
      DoFTools::make_sparsity_pattern(dof, dsp, c, false);
      k.reinit(dsp);
    } else {
      // this rank's cells; the rows they reach outside its dofs go to their owners
      DoFTools::make_sparsity_pattern(dof, dsp, c, false, types::subdomain_id(rank));
      k.reinit(owned, owned, dsp, comm, true);
    }
    rhs.reinit(dof.n_dofs());
    const QGauss<3> quad(s.degree + 1);
    FEValues<3> fv(mapping, fe, quad, update_gradients | update_JxW_values);
    const QGauss<2> fquad(s.degree + 1);
    FEFaceValues<3> ffv(mapping, fe, fquad,
                        update_values | update_normal_vectors | update_JxW_values |
                            update_quadrature_points);
    const unsigned n = fe.n_dofs_per_cell();
    FullMatrix<double> ke(n, n);
    Vector<double> fe_rhs(n);
    std::vector<types::global_dof_index> idx(n);
    std::vector<unsigned> comp(n);
    for (unsigned i = 0; i < n; ++i) comp[i] = fe.system_to_component_index(i).first;
    for (const auto& cell : dof.active_cell_iterators()) {
      if (n_ranks > 1 && cell->subdomain_id() != rank) continue;
      fv.reinit(cell);
      ke = 0;
      fe_rhs = 0;
      add_cell_stiffness(fv, comp, ke);
      if (air_load) add_cell_air_load(cell, ffv, fe_rhs, air_y);
      cell->get_dof_indices(idx);
      c.distribute_local_to_global(ke, fe_rhs, idx, k, rhs);
    }
    k.compress(VectorOperation::add);
    if (n_ranks > 1) sum_over_ranks(rhs);
    if (air_force) *air_force = 2 * (n_ranks > 1 ? Utilities::MPI::sum(air_y, comm) : air_y);
  }

  // The matrices of the march (chain_3d_dynamics.h), condensed with c (MPI: distributed by rows
  // like assemble's, the load summed over the ranks): stiffness
  // K + K_G (K_G of the prestress `prestress_solution`, with geometric = true), the consistent
  // mass M (both on one sparsity pattern) and the air load f.
  void assemble_dynamics(const AffineConstraints<double>& c, bool geometric,
                         TrilinosWrappers::SparseMatrix& k, TrilinosWrappers::SparseMatrix& m,
                         Vector<double>& rhs) const {
    DynamicSparsityPattern dsp(dof.n_dofs());
    if (n_ranks == 1) {
      DoFTools::make_sparsity_pattern(dof, dsp, c, false);
      k.reinit(dsp);
      m.reinit(dsp);
    } else {
      // as in assemble: this rank's cells, their rows outside its dofs sent to the owners
      DoFTools::make_sparsity_pattern(dof, dsp, c, false, types::subdomain_id(rank));
      k.reinit(owned, owned, dsp, comm, true);
      m.reinit(owned, owned, dsp, comm, true);
    }
    rhs.reinit(dof.n_dofs());
    const QGauss<3> quad(s.degree + 1);
    FEValues<3> fv(mapping, fe, quad, update_values | update_gradients | update_JxW_values);
    const QGauss<2> fquad(s.degree + 1);
    FEFaceValues<3> ffv(mapping, fe, fquad,
                        update_values | update_normal_vectors | update_JxW_values |
                            update_quadrature_points);
    const unsigned n = fe.n_dofs_per_cell();
    FullMatrix<double> ke(n, n), me(n, n);
    Vector<double> fe_rhs(n);
    std::vector<types::global_dof_index> idx(n);
    std::vector<unsigned> comp(n);
    for (unsigned i = 0; i < n; ++i) comp[i] = fe.system_to_component_index(i).first;
    const FEValuesExtractors::Vector disp(0);
    std::vector<Tensor<2, 3>> grad_u0(quad.size());
    double air_y = 0;
    for (const auto& cell : dof.active_cell_iterators()) {
      if (n_ranks > 1 && cell->subdomain_id() != rank) continue;
      fv.reinit(cell);
      ke = 0;
      me = 0;
      fe_rhs = 0;
      add_cell_stiffness(fv, comp, ke);
      if (geometric) fv[disp].get_function_gradients(prestress_solution, grad_u0);
      for (unsigned q = 0; q < quad.size(); ++q) {
        const double w = fv.JxW(q);
        // K_G,ij = int grad phi_i . sigma0 grad phi_j dV for c_i = c_j (chain_3d_dynamics.h)
        const Tensor<2, 3> sigma0 =
            geometric ? Tensor<2, 3>(stress_of(symmetrize(grad_u0[q]), lambda_lame, mu_lame))
                      : Tensor<2, 3>();
        for (unsigned i = 0; i < n; ++i)
          for (unsigned j = 0; j < n; ++j) {
            if (comp[i] != comp[j]) continue;
            me(i, j) += s.density * fv.shape_value(i, q) * fv.shape_value(j, q) * w;
            if (geometric) ke(i, j) += (fv.shape_grad(i, q) * (sigma0 * fv.shape_grad(j, q))) * w;
          }
      }
      add_cell_air_load(cell, ffv, fe_rhs, air_y);
      cell->get_dof_indices(idx);
      c.distribute_local_to_global(ke, fe_rhs, idx, k, rhs);
      c.distribute_local_to_global(me, idx, m);
    }
    k.compress(VectorOperation::add);
    m.compress(VectorOperation::add);
    rows->sum(rhs);
  }

  // MPI: the replicated v summed over the ranks (replicated_operator.h)
  void sum_over_ranks(Vector<double>& v) const { rows->sum(v); }

  unsigned solve_linear(const TrilinosWrappers::SparseMatrix& k, Vector<double>& x,
                        const Vector<double>& b) const {
    if (n_ranks == 1) return solve_elastic_cg_amg(k, x, b, dof, s.degree > 1, s.solver_tolerance);
    TrilinosWrappers::MPI::Vector xd(owned, comm), bd;
    rows->distribute(b, bd);
    const unsigned its =
        solve_elastic_cg_amg_distributed(k, xd, bd, dof, owned, s.degree > 1, s.solver_tolerance);
    rows->gather(xd, x);
    return its;
  }
  // y = K x for the replicated x, y (K distributed over the ranks)
  void multiply(const TrilinosWrappers::SparseMatrix& k, Vector<double>& y,
                const Vector<double>& x) const {
    ReplicatedMatrix(k, *rows).vmult(y, x);
  }
  // the AMG's constant modes (the rigid translations), restricted to this rank's rows
  std::vector<std::vector<bool>> amg_constant_modes() const {
    std::vector<std::vector<bool>> all;
    DoFTools::extract_constant_modes(dof, ComponentMask(), all);
    return restrict_constant_modes(all, owned);
  }

  // The body load of a unit acceleration along y, int rho phi_i . e_y dV, condensed with c (the
  // d'Alembert force of the sliding chain is -a times it), and the mass of the whole chain.
  Vector<double> unit_body_load(const AffineConstraints<double>& c, double* mass = nullptr) const {
    Vector<double> b(dof.n_dofs());
    const QGauss<3> quad(s.degree + 1);
    FEValues<3> fv(mapping, fe, quad, update_values | update_JxW_values);
    const unsigned n = fe.n_dofs_per_cell();
    Vector<double> local(n);
    std::vector<types::global_dof_index> idx(n);
    double m = 0;
    for (const auto& cell : dof.active_cell_iterators()) {
      if (n_ranks > 1 && cell->subdomain_id() != rank) continue;
      fv.reinit(cell);
      local = 0;
      for (unsigned q = 0; q < quad.size(); ++q) {
        m += s.density * fv.JxW(q);
        for (unsigned i = 0; i < n; ++i)
          if (fe.system_to_component_index(i).first == 1)
            local(i) += s.density * fv.shape_value(i, q) * fv.JxW(q);
      }
      cell->get_dof_indices(idx);
      c.distribute_local_to_global(local, idx, b);
    }
    if (n_ranks > 1) {
      sum_over_ranks(b);
      m = Utilities::MPI::sum(m, comm);
    }
    if (mass) *mass = 2 * m; // both halves
    return b;
  }

  // Displacement of node n's component c, or of the wall where the pair has no such node.
  double side_value(const ContactPair& p, bool b_side, unsigned c) const {
    if (b_side) return p.has_b ? solution(p.b.d[c]) : (c == 1 ? wall_shift : 0.0);
    return p.has_a ? solution(p.a.d[c]) : 0.0;
  }
  double relative(const ContactPair& p, unsigned c) const {
    return side_value(p, true, c) - side_value(p, false, c);
  }
  // The constraint relative(p, c) = value on the active set: u_b = u_a + value, or the one bead
  // node against the wall.
  void add_pair_constraint(AffineConstraints<double>& c, const ContactPair& p, unsigned comp,
                           double value) const {
    if (p.has_b) {
      c.add_line(p.b.d[comp]);
      if (p.has_a) c.add_entry(p.b.d[comp], p.a.d[comp], 1.0);
      c.set_inhomogeneity(p.b.d[comp], value);
    } else {
      // u_wall - u_a = value
      c.add_line(p.a.d[comp]);
      c.set_inhomogeneity(p.a.d[comp], (comp == 1 ? wall_shift : 0.0) - value);
    }
  }

  // One load state by the primal-dual active set: normal (Signorini) and, with tangential = true,
  // Tresca friction with the bound mu lambda of the previous iterate; tangential = false ties
  // every contact pair between beads tangentially (the prestress), while the wall pairs are
  // frictional in both stages.
  void solve_state(double shift, bool tangential) {
    const auto t0 = std::chrono::steady_clock::now();
    wall_shift = walls() ? shift : 0.0;
    AffineConstraints<double> base;
    base_constraints(base, shift);
    base.close();
    TrilinosWrappers::SparseMatrix k_base;
    Vector<double> rhs_base;
    assemble(base, k_base, rhs_base, tangential, &res.air_force);
    // PDAS constant: a nodal stiffness, E * area / h
    const double c_scale = s.youngs_modulus / h_target;
    const auto mu_of = [&](const ContactPair& p) {
      return p.wall() ? s.wall_friction : s.friction;
    };
    // the pair's z dofs are not held by the base constraints (u_z = 0 on the symmetry plane z = 0)
    const auto z_free = [&](const ContactPair& p) {
      return (!p.has_b || !base.is_constrained(p.b.d[2])) &&
             (!p.has_a || !base.is_constrained(p.a.d[2]));
    };
    if (!tangential)
      for (auto& p : pairs)
        p.state = p.g0 >= 0                            ? PairState::open
                  : (p.wall() && s.wall_friction == 0) ? PairState::slip
                                                       : PairState::stick;
    solution.reinit(dof.n_dofs());
    Vector<double> residual(dof.n_dofs());
    res.converged = false;
    res.active_set_iterations = 0;
    res.cg_iterations = 0;
    res.held = true;
    res.unbalanced_force = 0;
    // walls: the y translation of the chain, pinned at the centre of bead 0 while no wall pair
    // sticks (the header)
    const types::global_dof_index pin = centre_dofs[0][1];
    bool pinned = false, sliding = false, slide_refuted = false;
    res.sliding_acceleration = 0;
    res.linear_solver_failed = false;
    res.free_bead = -1;
    // the sliding chain's acceleration along y, its mass and unit body load (header)
    double accel = 0, mass = 0;
    Vector<double> body_base;
    if (walls() && tangential) body_base = unit_body_load(base, &mass);
    std::vector<double> lambda_prev(pairs.size(), 0);
    for (unsigned it = 0; it < s.max_active_set_iterations; ++it) {
      AffineConstraints<double> c;
      c.merge(base);
      pinned = walls();
      for (const auto& p : pairs) {
        if (p.state == PairState::open) continue;
        const bool frictional = tangential || p.wall();
        if (p.wall() && p.state == PairState::stick) pinned = false;
        // Eq.: g = g0 + u_b,x - u_a,x = 0 on the active set
        add_pair_constraint(c, p, 0, -p.g0);
        if (mu_of(p) > 0 || !frictional) {
          const bool tied = p.state == PairState::stick || !frictional;
          if (tied) add_pair_constraint(c, p, 1, p.ref_y);
          // z: tied in every active state (Mindlin's unidirectional approximation), or with
          // the friction cone like y (a slipping pair carries its friction force along z)
          if ((tied || !s.friction_cone) && z_free(p)) add_pair_constraint(c, p, 2, p.ref_z);
        }
      }
      if (pinned) {
        c.add_line(pin);
        c.set_inhomogeneity(pin, 0.0);
      }
      // a bead none of whose contacts sticks (no clamp, no pin) is free along y: a mechanism,
      // whose singular system CG cannot solve; the state is reported instead
      if (tangential || walls()) {
        std::vector<char> held_bead(s.n_beads, 0);
        if (!walls()) held_bead.front() = held_bead.back() = 1;
        if (pinned) held_bead.front() = 1;
        for (const auto& p : pairs)
          if (p.state == PairState::stick ||
              (!tangential && !p.wall() && p.state != PairState::open)) {
            const unsigned k = p.contact;
            if (k + 1 < s.n_beads)
              held_bead[k] = held_bead[k + 1] = 1;
            else
              held_bead[k + 1 == s.n_beads ? 0 : s.n_beads - 1] = 1;
          }
        res.free_bead = -1;
        for (unsigned k = 0; k < s.n_beads; ++k)
          if (!held_bead[k]) {
            res.free_bead = int(k);
            break;
          }
        if (res.free_bead >= 0) break;
      }
      c.close();
      TrilinosWrappers::SparseMatrix kc;
      Vector<double> rhs;
      assemble(c, kc, rhs, tangential);
      // slip: the friction force tau on b, -tau on a (both unconstrained rows)
      for (const auto& p : pairs)
        if (p.state == PairState::slip && (tangential || p.wall())) {
          if (p.has_b) rhs(p.b.d[1]) += p.slip_force;
          if (p.has_a) rhs(p.a.d[1]) -= p.slip_force;
          if (s.friction_cone && z_free(p)) {
            if (p.has_b) rhs(p.b.d[2]) += p.slip_force_z;
            if (p.has_a) rhs(p.a.d[2]) -= p.slip_force_z;
          }
        }
      // the sliding chain's d'Alembert force -rho a
      if (accel != 0) rhs.add(-accel, unit_body_load(c));
      Vector<double> x(dof.n_dofs());
      try {
        res.cg_iterations += solve_linear(kc, x, rhs);
      } catch (const SolverControl::NoConvergence&) {
        res.linear_solver_failed = true;
        break;
      }
      c.distribute(x);
      solution = x;
      // contact forces on b: f_contact = K u - f_ext on the contact rows (on a: the opposite)
      multiply(k_base, residual, solution);
      residual -= rhs_base;
      if (accel != 0) residual.add(accel, body_base);
      bool changed = false;
      double lmax = 0, dl = 0, wall_normal = 0;
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        auto& p = pairs[i];
        const auto force_on_b = [&](unsigned comp) {
          return p.has_b ? residual(p.b.d[comp]) : -residual(p.a.d[comp]);
        };
        p.lambda = p.state == PairState::open ? 0.0 : force_on_b(0);
        p.tau = p.state == PairState::open ? 0.0 : force_on_b(1);
        p.tau_z =
            p.state == PairState::open || !s.friction_cone || !z_free(p) ? 0.0 : force_on_b(2);
        p.reaction_z = p.state == PairState::open || !z_free(p) ? 0.0 : force_on_b(2);
        lmax = std::max(lmax, std::abs(p.lambda));
        dl = std::max(dl, std::abs(p.lambda - lambda_prev[i]));
        lambda_prev[i] = p.lambda;
        if (p.wall()) wall_normal += 2 * std::max(0.0, p.lambda);
      }
      // walls: the load beyond the friction both walls can give slides the chain along y; then
      // every wall pair slips against the slide (the direction of the load). The chain starts
      // sliding whenever the load exceeds the present friction; a slide whose own friction then
      // carries the load (it would decelerate, below) is refuted, and the chain is not tested
      // for sliding again.
      const double wall_capacity = s.wall_friction * wall_normal;
      const bool exceeds = walls() && std::abs(res.air_force) > wall_capacity;
      if (exceeds && !slide_refuted) sliding = true;
      const double slide = res.air_force > 0 ? 1.0 : -1.0;
      for (auto& p : pairs) {
        const double ck = c_scale * p.area;
        const double gap = p.g0 + relative(p, 0);
        // Signorini: A = {lambda - c g > 0}
        const bool active = p.lambda - ck * gap > 0;
        const double mu = mu_of(p);
        PairState next = PairState::open;
        double force = 0, force_z = 0;
        if (active) {
          if (!(tangential || p.wall()))
            next = PairState::stick;
          else if (p.wall() && sliding) {
            // friction on the bead -mu lambda slide: on b (-x wall), or minus it on a (+x wall)
            next = PairState::slip;
            force = (p.has_b ? -1.0 : 1.0) * slide * mu * std::max(0.0, p.lambda);
          } else {
            // Tresca with bound b = mu lambda: stick if |zeta| <= b, else slip with
            // tau = b zeta / |zeta|, zeta = tau - c s (opposing the relative slip s of b against
            // a): along y (Mindlin), or in the tangent plane (y, z) with the friction cone
            const double bound = mu * std::max(0.0, p.lambda);
            const double zeta = p.tau - ck * (relative(p, 1) - p.ref_y);
            const bool cone_z = s.friction_cone && z_free(p);
            const double zeta_z = cone_z ? p.tau_z - ck * (relative(p, 2) - p.ref_z) : 0.0;
            const double size = std::hypot(zeta, zeta_z);
            // the cone's direction for a pair that slipped already: tau - w c s, w = 1/2, the
            // same fixed point as zeta (tau parallel to -s). With w = 1 (zeta itself) the
            // direction iteration converges slowly (38 active-set iterations, h = a/3) or
            // oscillates (h = a/6, none in 300); w = 1/2 takes 10 and 12, w = 1/4 21 (the same
            // solution to 5 digits; 2 beads at 0.7 delta*, the Cattaneo-Mindlin case)
            constexpr double w = 0.5;
            const double dy = p.tau - w * ck * (relative(p, 1) - p.ref_y);
            const double dz = cone_z ? p.tau_z - w * ck * (relative(p, 2) - p.ref_z) : 0.0;
            const double size_w = std::hypot(dy, dz);
            if (mu > 0 && size <= bound)
              next = PairState::stick;
            else if (s.friction_cone && p.state == PairState::slip && size_w > 0) {
              next = PairState::slip;
              force = bound * dy / size_w;
              force_z = bound * dz / size_w;
            } else if (size > 0) {
              next = PairState::slip;
              force = bound * zeta / size;
              force_z = bound * zeta_z / size;
            } else
              next = PairState::slip; // mu = 0 and no tangential load: slip without force
          }
        }
        if (next != p.state) changed = true;
        if (std::hypot(force - p.slip_force, force_z - p.slip_force_z) >
            1e-7 * mu * (lmax + 1e-300))
          changed = true;
        p.state = next;
        p.slip_force = force;
        p.slip_force_z = force_z;
      }
      // a slide that decelerates (the friction of the sliding state carries the load) is no slide
      const double slide_accel =
          sliding && mass > 0 ? (res.air_force - slide * wall_capacity) / mass : 0.0;
      if (sliding && slide_accel * slide <= 0) {
        sliding = false;
        slide_refuted = true;
        changed = true;
      }
      const double pin_reaction = pinned ? 2 * residual(pin) : 0.0;
      res.unbalanced_force = pin_reaction - mass * accel;
      res.sliding_acceleration = accel;
      // held unless sliding, or the pin carries a share of the load (of the wall force without a
      // load)
      res.held =
          !sliding && (!pinned || std::abs(pin_reaction) <=
                                      1e-6 * std::max(std::abs(res.air_force), 1e-3 * wall_normal));
      // the next acceleration of the sliding chain: a = (F_air - mu_w sum F_wall) / M
      const double next_accel = sliding ? slide_accel : 0.0;
      if (std::abs(next_accel - accel) > 1e-7 * std::abs(res.air_force) / std::max(mass, 1e-300))
        changed = true;
      accel = next_accel;
      res.active_set_iterations = it + 1;
      if (!changed && dl <= 1e-6 * lmax) {
        res.converged = true;
        break;
      }
    }
    if (!tangential)
      for (auto& p : pairs) {
        p.ref_y = relative(p, 1);
        p.ref_z = relative(p, 2);
      }
    evaluate_contacts();
    res.wall_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  void save_prestress() {
    prestress_solution = solution;
    prestress_state.clear();
    prestress_lambda.clear();
    prestress_tau.clear();
    prestress_tau_z.clear();
    for (const auto& p : pairs) {
      prestress_state.push_back(p.state);
      prestress_lambda.push_back(p.lambda);
      prestress_tau.push_back(p.tau);
      prestress_tau_z.push_back(p.reaction_z);
    }
    prestressed = res.converged;
  }

  // The displaced centre (x, y) of every bead for the displacement u [m].
  std::vector<std::array<double, 2>> centres_of(const Vector<double>& u) const {
    std::vector<std::array<double, 2>> c(s.n_beads, {0.0, 0.0});
    for (unsigned k = 0; k < s.n_beads; ++k)
      for (unsigned comp = 0; comp < 2; ++comp)
        if (centre_dofs[k][comp] != numbers::invalid_dof_index)
          c[k][comp] = u(centre_dofs[k][comp]);
    return c;
  }

  // w^T (K + K_G) w for the rigid rotation w = e_z x (X - c_k) of bead k alone (unit angle),
  // both halves [N m / rad] (header)
  double rotation_stiffness(unsigned k, bool geometric) const {
    if (!prestressed)
      throw std::logic_error("Chain3dModel: rotation stiffness before solve_normal");
    if (k >= s.n_beads)
      throw std::invalid_argument("Chain3dModel: rotation stiffness needs a bead index");
    AffineConstraints<double> none;
    none.close();
    TrilinosWrappers::SparseMatrix kk, mm;
    Vector<double> f;
    assemble_dynamics(none, geometric, kk, mm, f);
    Vector<double> w(dof.n_dofs()), kw(dof.n_dofs());
    for (const auto& [d, p] : support)
      if (dof_bead[d] == k) {
        // u_x = -(Y - c_y), u_y = X - c_x
        if (component_of(d) == 0) w(d) = -p[1];
        if (component_of(d) == 1) w(d) = p[0] - centre(k);
      }
    // the rigid rotation as the constrained FE space holds it (hanging vertices interpolated)
    AffineConstraints<double> base;
    base_constraints(base, 0.0);
    base.close();
    base.distribute(w);
    multiply(kk, kw, w);
    return 2 * (w * kw);
  }

  // The linearized elastodynamics of the prestressed chain (chain_3d_dynamics.h).
  Chain3dMarchResult march(const Chain3dMarchSettings& ms) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!prestressed) throw std::logic_error("Chain3dModel::march needs a converged solve_normal");
    if (walls()) throw std::invalid_argument("Chain3dModel::march needs clamped ends");
    if (ms.kinematics == ContactKinematics::finite_rotations &&
        ms.contacts != MarchContacts::active_set)
      throw std::invalid_argument("Chain3dModel::march: finite rotations need the active set");
    if (!(ms.time_step > 0) || !(ms.end_time > 0) || !(ms.output_interval > 0) ||
        !(ms.after_breach >= 0))
      throw std::invalid_argument("Chain3dModel::march: time step, end time, output interval > 0");
    const NewmarkCoefficients nm(ms.newmark_gamma);
    Chain3dMarchResult out;
    // the increment's constraints: the base ones (homogeneous: no shift, no rotation) and every
    // pair in contact at the prestress tied in all free components
    AffineConstraints<double> base, c;
    base_constraints(base, 0.0);
    base.close();
    c.merge(base);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      if (prestress_state[i] == PairState::open) continue;
      for (unsigned comp = 0; comp < 3; ++comp)
        if (!base.is_constrained(pairs[i].b.d[comp]) && !base.is_constrained(pairs[i].a.d[comp]))
          add_pair_constraint(c, pairs[i], comp, 0.0);
    }
    c.close();
    TrilinosWrappers::SparseMatrix kc, mc, kb, mb, a_eff;
    Vector<double> fc, fb;
    assemble_dynamics(c, ms.geometric_stiffness, kc, mc, fc);
    assemble_dynamics(base, ms.geometric_stiffness, kb, mb, fb);
    const double dt = ms.time_step;
    const double c0 = 1 / (nm.beta * dt * dt), c1 = 1 / (nm.beta * dt), c2 = 1 / (2 * nm.beta) - 1;
    a_eff.copy_from(kc);
    a_eff.add(c0, mc);
    TrilinosWrappers::PreconditionAMG amg;
    const auto modes = amg_constant_modes();
    amg.initialize(a_eff, elastic_amg_data(s.degree > 1, modes));
    // MPI (replicated_operator.h): the march's vectors are whole on every rank, its matrices and
    // AMG distributed by rows; every rank runs the same steps on the same vectors
    using ReplicatedAmg = ReplicatedPreconditioner<TrilinosWrappers::PreconditionAMG>;
    const ReplicatedMatrix kc_op(kc, *rows), mc_op(mc, *rows), kb_op(kb, *rows), mb_op(mb, *rows),
        a_eff_op(a_eff, *rows);
    const ReplicatedAmg amg_op(amg, *rows);

    // the static response to the air load with the march's stiffness (K + K_G or K), by CG that
    // stops at the first direction of negative curvature (curvature_cg.h): past a buckling load
    // K + K_G is not positive definite and the static response no stable equilibrium. From that
    // direction (its constrained entries zeroed: a displacement of the tied chain), LOBPCG finds
    // the lowest eigenpair of the pencil (K + K_G, M) (lowest_mode.h; ms.unstable_mode):
    // lambda_min < 0, and sigma = sqrt(-lambda_min) is the growth rate of the fastest unstable
    // mode of the frozen-contact chain, whatever its shape (the air load excites only the modes
    // of its own symmetry)
    Vector<double> w_static(dof.n_dofs());
    {
      TrilinosWrappers::PreconditionAMG amg_static;
      amg_static.initialize(kc, elastic_amg_data(s.degree > 1, modes));
      const CurvatureCgResult cg = solve_cg_or_find_negative_curvature(
          kc_op, w_static, fc, ReplicatedAmg(amg_static, *rows), 20000,
          std::max(1e-300, s.solver_tolerance * fc.l2_norm()));
      out.static_iterations = cg.iterations;
      if (cg.outcome == CurvatureCgResult::Outcome::converged) {
        c.distribute(w_static);
        out.static_solved = true;
        out.static_load_work = 2 * (fc * w_static);
        for (const auto& ctr : centres_of(w_static)) out.static_deflection.push_back(ctr[1]);
      } else if (cg.outcome == CurvatureCgResult::Outcome::negative_curvature) {
        out.static_negative_curvature = true;
        if (ms.unstable_mode) {
          const ReplicatedAmg amg_static_op(amg_static, *rows);
          const LowestModes modes = lowest_modes(
              kc_op, mc_op, amg_static_op, [&](Vector<double>& v) { c.set_zero(v); },
              unstable_mode_guesses(cg.direction, amg_static_op,
                                    ms.unstable_modes + unstable_mode_guards),
              5000, 1e-6, ms.unstable_modes);
          out.unstable_modes_converged = modes.converged;
          out.unstable_mode_iterations = modes.iterations;
          for (std::size_t j = 0; j < modes.modes.size(); ++j) {
            Chain3dMarchResult::UnstableMode mode;
            mode.eigenvalue = modes.eigenvalues[j];
            mode.growth_rate = mode.eigenvalue < 0 ? std::sqrt(-mode.eigenvalue) : 0.0;
            mode.converged = modes.mode_converged[j];
            Vector<double> x = modes.modes[j];
            c.distribute(x);
            double largest = 0;
            for (const auto& ctr : centres_of(x)) {
              mode.deflection.push_back(ctr[1]);
              largest = std::max(largest, std::abs(ctr[1]));
            }
            if (largest > 0)
              for (double& y : mode.deflection) y /= largest;
            out.unstable_modes.push_back(std::move(mode));
          }
        }
      }
    }
    out.setup_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // a resumed march: the checkpoint's results so far, this piece's setup and static response
    const Chain3dMarchState* const from = ms.resume;
    if (from) {
      check_resumable(*from, ms);
      Chain3dMarchResult piece = out;
      out = from->so_far;
      out.static_solved = piece.static_solved;
      out.static_load_work = piece.static_load_work;
      out.static_deflection = piece.static_deflection;
      out.static_iterations = piece.static_iterations;
      out.static_negative_curvature = piece.static_negative_curvature;
      out.unstable_modes = piece.unstable_modes;
      out.unstable_modes_converged = piece.unstable_modes_converged;
      out.unstable_mode_iterations = piece.unstable_mode_iterations;
      out.setup_seconds = piece.setup_seconds;
      out.interrupted = false;
      out.resumed_from = from->step;
    }

    const unsigned nc = s.n_beads - 1;
    const unsigned every = std::max(1u, unsigned(std::lround(ms.output_interval / dt)));
    const auto c_pre = centres_of(prestress_solution);
    Vector<double> w(dof.n_dofs()), v(dof.n_dofs()), acc(dof.n_dofs()), w_new(dof.n_dofs()),
        z(dof.n_dofs()), rhs(dof.n_dofs()), reaction(dof.n_dofs());
    std::vector<double> amplitude; // the largest |w_y| of a bead centre, at the outputs
    if (from) {
      std::copy(from->w.begin(), from->w.end(), w.begin());
      std::copy(from->v.begin(), from->v.end(), v.begin());
      std::copy(from->a.begin(), from->a.end(), acc.begin());
      amplitude = from->amplitude;
    }
    const auto centres_now = [&]() {
      auto ctr = centres_of(w);
      for (unsigned k = 0; k < s.n_beads; ++k) ctr[k][0] += c_pre[k][0], ctr[k][1] += c_pre[k][1];
      return ctr;
    };
    const auto overlaps = [&](const std::vector<std::array<double, 2>>& ctr) {
      std::vector<double> o(nc);
      for (unsigned k = 0; k < nc; ++k)
        o[k] = bead_pair_overlap(s.radius, spacing,
                                 {ctr[k + 1][0] - ctr[k][0], ctr[k + 1][1] - ctr[k][1]});
      return o;
    };
    std::vector<double> overlap_prev = from ? from->overlap : overlaps(c_pre);
    // the prestress's normal force of every contact, and its flat-punch lift-off moment a F / 3
    // (the tilted patch loses contact at its edge there; Johnson 1985 Sec. 5.2)
    std::vector<double> fn0(nc, 0.0);
    for (std::size_t i = 0; i < pairs.size(); ++i)
      if (prestress_state[i] != PairState::open && pairs[i].contact < nc)
        fn0[pairs[i].contact] += 2 * prestress_lambda[i];
    // every step: the linear contact forces, the residual of the base system on the pairs' b rows
    // plus the prestress's, summed per contact; the rolling moment about z of the forces on bead
    // k+1 about the contact centre (Contact3dResult::rolling_moment); the tension the tied pairs
    // would carry; the friction ratio and the moment against the lift-off moment
    std::vector<double> fn(nc), ft(nc), moment(nc);
    // active_set (chain_3d_dynamics.h): every pair's state, the slip force of a slipping pair
    // (along y on b), and the relative tangential displacement (y, z) of the increment at the
    // last step; the prestress's gap of the pairs apart at the prestress (0 for those in contact)
    const bool update = ms.contacts == MarchContacts::active_set;
    std::vector<PairState> state = prestress_state;
    std::vector<double> slip_force(pairs.size(), 0.0), rel_y(pairs.size(), 0.0),
        rel_z(pairs.size(), 0.0), g_pre(pairs.size(), 0.0);
    for (std::size_t i = 0; i < pairs.size(); ++i)
      if (prestress_state[i] == PairState::open)
        g_pre[i] =
            pairs[i].g0 + prestress_solution(pairs[i].b.d[0]) - prestress_solution(pairs[i].a.d[0]);
    if (from && update)
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        state[i] = PairState(from->pair_state[i]);
        slip_force[i] = from->slip_force[i];
        rel_y[i] = from->rel_y[i];
        rel_z[i] = from->rel_z[i];
      }
    // The part of every pair's gap the linear kinematics leave out (rigid_motion_gap_correction):
    // dg[i] from the beads' rigid motions, the centres' displacement (prestress and increment)
    // and the rotation about z at the centre, theta_k = 1/2 (du_y/dx - du_x/dy), a linear
    // functional of w (the shape function gradients at the centre; `record` reports it too).
    // finite_rotations puts it into the ties and the Signorini condition; both report it.
    const bool finite = ms.kinematics == ContactKinematics::finite_rotations;
    std::vector<std::vector<std::pair<types::global_dof_index, double>>> rotation_of(s.n_beads);
    for (unsigned k = 0; k < s.n_beads; ++k) {
      const auto found = GridTools::find_active_cell_around_point(
          mapping, dof, Point<3>(centre(k), 0, 1e-6 * s.radius));
      FEValues<3> fv(mapping, fe, Quadrature<3>(found.second), update_gradients);
      fv.reinit(found.first);
      std::vector<types::global_dof_index> idx(fe.n_dofs_per_cell());
      found.first->get_dof_indices(idx);
      for (unsigned j = 0; j < fe.n_dofs_per_cell(); ++j) {
        const unsigned comp = fe.system_to_component_index(j).first;
        const Tensor<1, 3> g = fv.shape_grad(j, 0);
        if (comp == 1) rotation_of[k].emplace_back(idx[j], 0.5 * g[0]);
        if (comp == 0) rotation_of[k].emplace_back(idx[j], -0.5 * g[1]);
      }
    }
    std::vector<double> dg(pairs.size(), 0.0), dg_next(pairs.size(), 0.0);
    const auto gap_corrections = [&](const Vector<double>& wv, std::vector<double>& out_dg) {
      auto ctr = centres_of(wv);
      std::vector<double> theta(s.n_beads, 0.0);
      for (unsigned k = 0; k < s.n_beads; ++k) {
        ctr[k][0] += c_pre[k][0] + centre(k);
        ctr[k][1] += c_pre[k][1];
        for (const auto& [d, coef] : rotation_of[k]) theta[k] += coef * wv(d);
      }
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        const ContactPair& p = pairs[i];
        if (p.contact >= nc) continue;
        const unsigned ka = p.contact, kb = p.contact + 1;
        const double g_lin = g_pre[i] + wv(p.b.d[0]) - wv(p.a.d[0]);
        const double d_y = prestress_solution(p.b.d[1]) + wv(p.b.d[1]) -
                           prestress_solution(p.a.d[1]) - wv(p.a.d[1]);
        out_dg[i] = rigid_motion_gap_correction({p.a.p[0] - centre(ka), p.a.p[1]},
                                                {p.b.p[0] - centre(kb), p.b.p[1]}, ctr[ka], ctr[kb],
                                                theta[ka], theta[kb], g_lin, d_y);
      }
    };
    // the largest |dg| of a pair in contact over the prestress's overlap, this step
    const auto note_gap_corrections = [&]() {
      gap_corrections(w, dg_next);
      for (std::size_t i = 0; i < pairs.size(); ++i)
        if (pairs[i].contact < nc && (update ? state[i] : prestress_state[i]) != PairState::open)
          out.max_gap_correction_over_overlap =
              std::max(out.max_gap_correction_over_overlap, std::abs(dg_next[i]) / s.overlap);
    };
    const auto count_pairs = [&]() {
      std::vector<unsigned> active(nc, 0), slipping(nc, 0);
      for (std::size_t i = 0; i < pairs.size(); ++i)
        if (pairs[i].contact < nc && state[i] != PairState::open) {
          ++active[pairs[i].contact];
          if (state[i] == PairState::slip) ++slipping[pairs[i].contact];
        }
      return std::make_pair(active, slipping);
    };
    // At t = 0 the forces are the prestress's (w = 0: the load is switched on just after it; the
    // residual with a(0) = 0 would count the load's share on the contact nodes as contact force)
    const auto contact_forces = [&](double t) {
      if (t > 0) {
        kb_op.vmult(reaction, w);
        mb_op.vmult_add(reaction, acc);
        reaction -= fb;
      } else
        reaction = 0;
      std::fill(fn.begin(), fn.end(), 0.0);
      std::fill(ft.begin(), ft.end(), 0.0);
      std::fill(moment.begin(), moment.end(), 0.0);
      std::vector<double> tension(nc, 0.0);
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        const auto& p = pairs[i];
        if ((!update && prestress_state[i] == PairState::open) || p.contact >= nc) continue;
        const double lambda = prestress_lambda[i] + reaction(p.b.d[0]);
        const double tau = prestress_tau[i] + reaction(p.b.d[1]);
        fn[p.contact] += 2 * lambda;
        ft[p.contact] += 2 * tau;
        moment[p.contact] += 2 * (p.b.p[1] * lambda - (p.b.p[0] - mid_plane(p.contact)) * tau);
        tension[p.contact] += 2 * std::max(0.0, -lambda);
      }
      for (unsigned k = 0; k < nc; ++k) {
        out.max_normal_force_over_prestress =
            std::max(out.max_normal_force_over_prestress, fn[k] / fn0[k]);
        const double ratio = s.friction > 0 && fn[k] > 0 ? std::abs(ft[k]) / (s.friction * fn[k])
                                                         : std::numeric_limits<double>::infinity();
        out.max_friction_ratio = std::max(out.max_friction_ratio, ratio);
        if (ratio > 1 && !out.yielded) {
          out.yielded = true;
          out.yield_time = t;
          out.yield_contact = int(k);
        }
        out.max_tension_fraction = std::max(out.max_tension_fraction, tension[k] / fn0[k]);
        const double m_ratio = std::abs(moment[k]) / (a_hertz * fn0[k] / 3);
        out.max_rolling_moment_ratio = std::max(out.max_rolling_moment_ratio, m_ratio);
        if (m_ratio >= 1 && out.liftoff_time < 0) {
          out.liftoff_time = t;
          out.liftoff_contact = int(k);
        }
      }
    };
    // one output: centres, rotations, overlaps, contact forces and moments
    const auto record = [&](double t) {
      const auto ctr = centres_now();
      out.time.push_back(t);
      out.centre_displacement.push_back(ctr);
      std::vector<double> rot(s.n_beads, 0.0);
      for (unsigned k = 0; k < s.n_beads; ++k)
        for (const auto& [d, coef] : rotation_of[k])
          rot[k] += coef * (prestress_solution(d) + w(d));
      out.centre_rotation.push_back(rot);
      out.overlap.push_back(overlaps(ctr));
      out.normal_force.push_back(fn);
      out.tangential_force.push_back(ft);
      out.rolling_moment.push_back(moment);
      const auto [active, slipping] = count_pairs();
      out.active_pairs.push_back(active);
      out.slip_pairs.push_back(slipping);
      double amp = 0;
      for (unsigned k = 0; k < s.n_beads; ++k)
        amp = std::max(amp, std::abs(ctr[k][1] - c_pre[k][1]));
      amplitude.push_back(amp);
      if (ms.output) ms.output(out);
    };
    if (!from) {
      contact_forces(0.0);
      record(0.0);
    }
    SolverControl control(20000, 1.0);
    SolverCG<Vector<double>> cg(control);
    // one CG solve for w_new (its first guess in, the solution out) with the right-hand side rhs
    // to the relative tolerance; false where it fails (linear_solver_failed)
    const auto solve = [&](const auto& op) {
      control.set_tolerance(std::max(1e-300, s.solver_tolerance * rhs.l2_norm()));
      try {
        cg.solve(op, w_new, rhs, amg_op);
      } catch (const SolverControl::NoConvergence&) {
        out.linear_solver_failed = true;
        return false;
      }
      out.cg_iterations += control.last_step();
      return true;
    };

    // active_set: one time step's primal-dual active set (chain_3d_dynamics.h). The tied systems
    // are operators on the base matrix a_base = K + K_G + c0 M (tied_operator.h), preconditioned
    // by the AMG of the tie set it was last built for; it is rebuilt (the tied matrix assembled
    // anew) when a step's first solve takes more than 1.5 times the iterations of the first step's
    // first solve after the last build.
    // The cutback (Chain3dMarchSettings::max_step_cuts): Newmark's coefficients and the base
    // matrix of the step size dt / 2^depth, built when first needed (depth 0: dt)
    struct StepScheme {
      double h = 0, c0 = 0, c1 = 0, c2 = 0;
      TrilinosWrappers::SparseMatrix a_base;
      std::optional<ReplicatedMatrix> a_op; // a_base on the replicated vectors
    };
    std::vector<std::unique_ptr<StepScheme>> schemes(ms.max_step_cuts + 1);
    const auto scheme = [&](unsigned depth) -> const StepScheme& {
      auto& sc = schemes[depth];
      if (!sc) {
        sc = std::make_unique<StepScheme>();
        sc->h = dt / double(1u << depth);
        sc->c0 = 1 / (nm.beta * sc->h * sc->h);
        sc->c1 = 1 / (nm.beta * sc->h);
        sc->c2 = c2;
        sc->a_base.copy_from(kb);
        sc->a_base.add(sc->c0, mb);
        sc->a_op.emplace(sc->a_base, *rows, true);
      }
      return *sc;
    };
    const double c_scale = s.youngs_modulus / h_target; // the active set's constant (solve_state)
    const auto z_free = [&](const ContactPair& p) {
      return !base.is_constrained(p.b.d[2]) && !base.is_constrained(p.a.d[2]);
    };
    const auto ties_of_state = [&]() {
      std::vector<DofTie> ties;
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        if (state[i] == PairState::open) continue;
        const ContactPair& p = pairs[i];
        ties.push_back({p.b.d[0], p.a.d[0], -g_pre[i] - dg[i]}); // the gap closed: g = 0
        if (state[i] == PairState::stick) ties.push_back({p.b.d[1], p.a.d[1], rel_y[i]});
        if (z_free(p)) ties.push_back({p.b.d[2], p.a.d[2], rel_z[i]});
      }
      return ties;
    };
    // CG's iterations in the first active-set iteration of the first step after the last AMG
    // build (the first iterations of later steps compare with it: like with like, each starting
    // from the predictor)
    unsigned reference_iterations = 0;
    // a resumed march builds the AMG of its state's tie set before its first solve
    bool rebuild = from && update;
    const auto rebuild_amg = [&](const std::vector<DofTie>& ties) {
      AffineConstraints<double> tied;
      tied.merge(base);
      for (const DofTie& tie : ties) {
        tied.add_line(tie.slave);
        tied.add_entry(tie.slave, tie.master, 1.0);
      }
      tied.close();
      TrilinosWrappers::SparseMatrix k_tied, m_tied;
      Vector<double> f_tied;
      assemble_dynamics(tied, ms.geometric_stiffness, k_tied, m_tied, f_tied);
      amg.clear();
      a_eff.copy_from(k_tied);
      a_eff.add(c0, m_tied);
      amg.initialize(a_eff, elastic_amg_data(s.degree > 1, modes));
      ++out.amg_rebuilds;
      reference_iterations = 0;
    };
    Vector<double> f_step(dof.n_dofs()), f_pairs(dof.n_dofs()), a_new(dof.n_dofs());
    std::vector<double> lambda_now(pairs.size()); // the pairs' total normal force, this iterate
    // z = c0 w_n + c1 v_n + c2 a_n of the step scheme sc; w_new enters as the first guess and
    // leaves as w_{n+1}, the states as those of w_{n+1}. A runaway: a force that is not finite
    // (returned at once, the states left as they are), or a step that ends with a gap's
    // rigid-motion part beyond R / 20 (a rotation of about 0.3 rad, where this march's rotations
    // stay below 0.02; the iterates of the step that opens a contact may pass it on the way).
    // The AMG's rebuild rule watches the steps of size dt only (first_level)
    const double runaway_gap = 0.05 * s.radius;
    const auto contact_step = [&](const Vector<double>& zn, const StepScheme& sc,
                                  bool first_level) {
      mb_op.vmult(f_step, zn);
      f_step += fb;
      bool settled = false;
      bool next_ready = false; // dg_next holds the corrections of the current w_new
      for (unsigned it = 0; it < ms.max_contact_iterations && !settled; ++it) {
        // finite rotations: the gaps' rigid-motion part from the last iterate (the predictor
        // first), a fixed point with the active set
        if (finite) {
          if (next_ready)
            dg.swap(dg_next);
          else
            gap_corrections(w_new, dg);
          next_ready = false;
        }
        const std::vector<DofTie> ties = ties_of_state();
        if (rebuild) {
          rebuild_amg(ties);
          rebuild = false;
        }
        // the contact forces of the pairs not tied, as loads: on b the total force's increment
        // from the prestress (an open pair releases its prestress force), minus it on a
        f_pairs = f_step;
        for (std::size_t i = 0; i < pairs.size(); ++i) {
          const ContactPair& p = pairs[i];
          const auto load = [&](unsigned comp, double f) {
            f_pairs(p.b.d[comp]) += f;
            f_pairs(p.a.d[comp]) -= f;
          };
          if (state[i] == PairState::open) {
            load(0, -prestress_lambda[i]);
            load(1, -prestress_tau[i]);
            if (z_free(p)) load(2, -prestress_tau_z[i]);
          } else if (state[i] == PairState::slip)
            load(1, slip_force[i] - prestress_tau[i]);
        }
        const TiedOperator<ReplicatedMatrix> op(*sc.a_op, ties);
        op.condense_rhs(f_pairs, rhs);
        base.set_zero(rhs);
        base.set_zero(w_new);
        op.restrict(w_new);
        if (!solve(op)) return StepOutcome::solver_failed;
        const unsigned its = control.last_step();
        if (first_level && it == 0 && reference_iterations == 0)
          reference_iterations = std::max(its, 10u);
        else if (first_level && it == 0 && 2 * its > 3 * reference_iterations)
          rebuild = true;
        op.expand(w_new);
        base.distribute(w_new);
        ++out.contact_iterations;
        // the total contact forces on b: the prestress's and the step's reaction
        a_new.equ(sc.c0, w_new);
        a_new.add(-1.0, zn);
        kb_op.vmult(reaction, w_new);
        mb_op.vmult_add(reaction, a_new);
        reaction -= fb;
        // settled when no pair changes state and no slip force (the bound mu lambda of the last
        // iterate: a fixed point) moves by more than 1e-7 mu max |lambda|
        double lmax = 0;
        for (std::size_t i = 0; i < pairs.size(); ++i) {
          lambda_now[i] = prestress_lambda[i] + reaction(pairs[i].b.d[0]);
          lmax = std::max(lmax, std::abs(lambda_now[i]));
        }
        if (!std::isfinite(lmax)) return StepOutcome::runaway;
        bool changed = false;
        for (std::size_t i = 0; i < pairs.size(); ++i) {
          const ContactPair& p = pairs[i];
          const double lambda = lambda_now[i];
          const double tau = prestress_tau[i] + reaction(p.b.d[1]);
          // Signorini on the total gap: A = {lambda - c g > 0}
          const double ck = c_scale * p.area;
          const double gap = g_pre[i] + dg[i] + w_new(p.b.d[0]) - w_new(p.a.d[0]);
          PairState next = PairState::open;
          double force = 0;
          if (lambda - ck * gap > 0) {
            // Tresca with the bound mu lambda on the step's relative slip
            const double bound = s.friction * std::max(0.0, lambda);
            const double zeta = tau - ck * (w_new(p.b.d[1]) - w_new(p.a.d[1]) - rel_y[i]);
            if (std::abs(zeta) <= bound)
              next = PairState::stick;
            else {
              next = PairState::slip;
              force = zeta > 0 ? bound : -bound;
            }
          }
          if (next != state[i] ||
              std::abs(force - slip_force[i]) > 1e-7 * s.friction * (lmax + 1e-300))
            changed = true;
          state[i] = next;
          slip_force[i] = force;
        }
        // finite rotations: settled also when the gaps' rigid-motion part has stopped moving
        if (finite && !changed) {
          gap_corrections(w_new, dg_next);
          next_ready = true;
          for (std::size_t i = 0; i < pairs.size() && !changed; ++i)
            changed = std::abs(dg_next[i] - dg[i]) > 1e-4 * s.overlap;
        }
        settled = !changed;
      }
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        rel_y[i] = w_new(pairs[i].b.d[1]) - w_new(pairs[i].a.d[1]);
        rel_z[i] = w_new(pairs[i].b.d[2]) - w_new(pairs[i].a.d[2]);
      }
      if (finite) {
        gap_corrections(w_new, dg_next);
        for (const double g : dg_next)
          if (!(std::abs(g) <= runaway_gap)) return StepOutcome::runaway;
      }
      return settled ? StepOutcome::settled : StepOutcome::unsettled;
    };
    // Newmark of the step size h (coefficients c0, c1, c2): z = c0 w_n + c1 v_n + c2 a_n and the
    // solves' first guess, the Taylor predictor w_n + h v_n + h^2/2 a_n; then, with w_new the
    // solution, a_{n+1} = c0 (w_{n+1} - w_n) - c1 v_n - c2 a_n and
    // v_{n+1} = v_n + h ((1 - gamma) a_n + gamma a_{n+1})
    const auto newmark_predict = [&](double h, double c0h, double c1h, double c2h) {
      z.equ(c0h, w);
      z.add(c1h, v, c2h, acc);
      w_new = w;
      w_new.add(h, v, 0.5 * h * h, acc);
    };
    const auto newmark_update = [&](double h, double c0h, double c1h, double c2h) {
      z = w_new;
      z -= w;
      z *= c0h;
      z.add(-c1h, v, -c2h, acc); // a_{n+1}
      v.add(h * (1 - nm.gamma), acc, h * nm.gamma, z);
      acc = z;
      w = w_new;
      out.smallest_time_step = out.smallest_time_step > 0 ? std::min(out.smallest_time_step, h) : h;
    };
    // one step of size dt / 2^depth by the active set; with the cutback, a step that does not
    // settle or runs away is done again from its start as two steps of half its size
    const auto advance = [&](const auto& self, unsigned depth) -> StepOutcome {
      const StepScheme& sc = scheme(depth);
      newmark_predict(sc.h, sc.c0, sc.c1, sc.c2);
      const bool can_cut = depth < ms.max_step_cuts;
      std::vector<PairState> state_0;
      std::vector<double> slip_0, rel_y_0, rel_z_0;
      if (can_cut) {
        state_0 = state;
        slip_0 = slip_force;
        rel_y_0 = rel_y;
        rel_z_0 = rel_z;
      }
      const StepOutcome o = contact_step(z, sc, depth == 0);
      if (o == StepOutcome::solver_failed || (o == StepOutcome::runaway && !can_cut)) return o;
      if (o != StepOutcome::settled && can_cut) {
        state.swap(state_0);
        slip_force.swap(slip_0);
        rel_y.swap(rel_y_0);
        rel_z.swap(rel_z_0);
        if (depth == 0) ++out.cut_steps;
        for (int half = 0; half < 2; ++half) {
          const StepOutcome oh = self(self, depth + 1);
          if (oh == StepOutcome::solver_failed || oh == StepOutcome::runaway) return oh;
        }
        return StepOutcome::settled;
      }
      if (o == StepOutcome::unsettled) ++out.unconverged_steps;
      newmark_update(sc.h, sc.c0, sc.c1, sc.c2);
      return o;
    };
    const unsigned n_steps = unsigned(std::ceil(ms.end_time / dt - 1e-9));
    double t_stop = from && out.breached ? std::min(ms.end_time, from->stop_time) : ms.end_time;
    // the state after step `step` (a checkpoint)
    const auto checkpoint = [&](unsigned step) {
      Chain3dMarchState st;
      st.step = step;
      st.w.assign(w.begin(), w.end());
      st.v.assign(v.begin(), v.end());
      st.a.assign(acc.begin(), acc.end());
      if (update)
        for (std::size_t i = 0; i < pairs.size(); ++i) {
          st.pair_state.push_back(int(state[i]));
          st.slip_force.push_back(slip_force[i]);
          st.rel_y.push_back(rel_y[i]);
          st.rel_z.push_back(rel_z[i]);
        }
      st.overlap = overlap_prev;
      st.amplitude = amplitude;
      st.stop_time = t_stop;
      st.so_far = out;
      st.so_far.wall_seconds =
          (from ? from->so_far.wall_seconds : 0.0) +
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      fingerprint(st, ms);
      ms.checkpoint(st);
    };
    for (unsigned step = (from ? from->step : 0) + 1; step <= n_steps; ++step) {
      const double t = step * dt;
      // Newmark: (K + K_G + c0 M) w_{n+1} = f + M (c0 w_n + c1 v_n + c2 a_n)
      if (update) {
        const StepOutcome o = advance(advance, 0);
        if (o == StepOutcome::solver_failed) break;
        if (o == StepOutcome::runaway) {
          out.diverged = true;
          break;
        }
      } else {
        newmark_predict(dt, c0, c1, c2);
        mc_op.vmult(rhs, z);
        rhs += fc;
        c.set_zero(rhs);
        if (!solve(a_eff_op)) break;
        c.distribute(w_new);
        newmark_update(dt, c0, c1, c2);
      }
      out.steps = step;
      contact_forces(t);
      note_gap_corrections();
      if (update && out.separation_time < 0) {
        const auto active = count_pairs().first;
        for (unsigned k = 0; k < nc; ++k)
          if (active[k] == 0) {
            out.separation_time = t;
            out.separation_contact = int(k);
            break;
          }
      }
      // the breach: the first contact whose overlap from the centres reaches 0 (interpolated)
      const auto ov = overlaps(centres_now());
      for (unsigned k = 0; k < nc && !out.breached; ++k)
        if (ov[k] <= 0) {
          out.breached = true;
          out.breach_contact = int(k);
          const double f = overlap_prev[k] / (overlap_prev[k] - ov[k]);
          out.chain_lifetime = t - dt + f * dt;
          t_stop = std::min(ms.end_time, t + ms.after_breach);
        }
      overlap_prev = ov;
      if (ms.progress) ms.progress(step, t);
      const bool last =
          (out.breached && ms.stop_at_breach && t >= t_stop - 1e-12 * dt) || step == n_steps;
      if (step % every == 0 || last) record(t);
      bool stop = ms.stop_requested && ms.stop_requested();
      // MPI: a signal may reach the ranks in different steps; all stop where the first saw it
      if (n_ranks > 1) stop = Utilities::MPI::max(int(stop), comm) == 1;
      if (ms.checkpoint &&
          (last || stop || (ms.checkpoint_every > 0 && step % ms.checkpoint_every == 0)))
        checkpoint(step);
      if (stop && !last) {
        out.interrupted = true;
        break;
      }
      if (last) break;
    }
    // the growth rate over the second half of the march (up to the breach)
    const double t_end = out.breached ? out.chain_lifetime : out.time.back();
    out.growth_rate = exponential_growth_rate(out.time, amplitude, 0.5 * t_end, t_end);
    out.wall_seconds = (from ? from->so_far.wall_seconds : 0.0) +
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }

  // what a checkpoint must match to be resumed (Chain3dMarchState)
  void fingerprint(Chain3dMarchState& st, const Chain3dMarchSettings& ms) const {
    st.n_dofs = dof.n_dofs();
    st.n_pairs = pairs.size();
    st.prestress_norm = prestress_solution.l2_norm();
    st.time_step = ms.time_step;
    st.newmark_gamma = ms.newmark_gamma;
    st.output_interval = ms.output_interval;
    st.contacts = int(ms.contacts);
    st.kinematics = int(ms.kinematics);
    st.geometric_stiffness = ms.geometric_stiffness;
  }

  // throws std::invalid_argument naming what differs
  void check_resumable(const Chain3dMarchState& from, const Chain3dMarchSettings& ms) const {
    Chain3dMarchState here;
    fingerprint(here, ms);
    const auto differs = [](const std::string& what, double was, double is) {
      std::ostringstream m;
      m << "the march checkpoint's " << what << " is " << was << ", this chain's " << is;
      throw std::invalid_argument(m.str());
    };
    if (from.n_dofs != here.n_dofs) differs("number of dofs", double(from.n_dofs), here.n_dofs);
    if (from.n_pairs != here.n_pairs)
      differs("number of contact node pairs", double(from.n_pairs), double(here.n_pairs));
    if (std::abs(from.prestress_norm - here.prestress_norm) > 1e-8 * here.prestress_norm)
      differs("prestress norm", from.prestress_norm, here.prestress_norm);
    if (from.time_step != here.time_step) differs("time step", from.time_step, here.time_step);
    if (from.newmark_gamma != here.newmark_gamma)
      differs("Newmark gamma", from.newmark_gamma, here.newmark_gamma);
    if (from.output_interval != here.output_interval)
      differs("output interval", from.output_interval, here.output_interval);
    if (from.contacts != here.contacts)
      differs("contacts (0 frozen, 1 active set)", from.contacts, here.contacts);
    if (from.kinematics != here.kinematics)
      differs("contact kinematics (0 linear, 1 finite rotations)", from.kinematics,
              here.kinematics);
    if (from.geometric_stiffness != here.geometric_stiffness)
      differs("geometric stiffness (0/1)", from.geometric_stiffness, here.geometric_stiffness);
    const bool sized =
        from.w.size() == here.n_dofs && from.v.size() == here.n_dofs &&
        from.a.size() == here.n_dofs &&
        (ms.contacts != MarchContacts::active_set ||
         (from.pair_state.size() == here.n_pairs && from.slip_force.size() == here.n_pairs &&
          from.rel_y.size() == here.n_pairs && from.rel_z.size() == here.n_pairs)) &&
        from.overlap.size() + 1 == s.n_beads;
    if (!sized) throw std::invalid_argument("the march checkpoint's vectors have the wrong sizes");
    for (int ps : from.pair_state)
      if (ps < 0 || ps > 2) throw std::invalid_argument("the march checkpoint's pair states");
  }

  void evaluate_contacts() {
    res.contacts.assign(s.n_beads - 1, Contact3dResult{});
    res.wall_contacts.assign(walls() ? 2 : 0, Contact3dResult{});
    res.centre_displacement = centres_of(solution);
    res.centre_rotation.assign(s.n_beads, 0.0);
    for (unsigned k = 0; k < s.n_beads; ++k) {
      // the gradient just inside the bead at its centre (a vertex of several cells)
      std::vector<Tensor<1, 3>> g(3);
      VectorTools::point_gradient(mapping, dof, solution, Point<3>(centre(k), 0, 1e-6 * s.radius),
                                  g);
      res.centre_rotation[k] = 0.5 * (g[1][0] - g[0][1]);
    }
    for (unsigned k = 0; k + 1 < s.n_beads + (walls() ? 2 : 0); ++k) {
      const bool wall = k + 1 >= s.n_beads;
      Contact3dResult& cr = wall ? res.wall_contacts[k + 1 - s.n_beads] : res.contacts[k];
      // R* of two equal spheres, or of a sphere on a plane
      const double r_eff = wall ? s.radius : 0.5 * s.radius;
      // the force on the bead at the +x wall is minus the force on the wall side b
      const double sign_t = k == s.n_beads ? -1.0 : 1.0;
      // rolling moment and force centre (see Contact3dResult), reference and deformed
      if (!wall) {
        const double cx = mid_plane(k);
        const double cx_cur =
            cx + 0.5 * (res.centre_displacement[k][0] + res.centre_displacement[k + 1][0]);
        const double cy_cur =
            0.5 * (res.centre_displacement[k][1] + res.centre_displacement[k + 1][1]);
        double fy = 0, fy_cur = 0, fsum = 0;
        cr.active_y_min = cr.active_y_max = 0;
        bool first = true;
        for (const auto& p : pairs) {
          if (p.contact != k) continue;
          const double xb = p.b.p[0], yb = p.b.p[1];
          const double xb_cur = xb + solution(p.b.d[0]), yb_cur = yb + solution(p.b.d[1]);
          cr.rolling_moment += 2 * (yb * p.lambda - (xb - cx) * p.tau);
          cr.rolling_moment_current +=
              2 * ((yb_cur - cy_cur) * p.lambda - (xb_cur - cx_cur) * p.tau);
          fy += yb * p.lambda;
          fy_cur += (yb_cur - cy_cur) * p.lambda;
          fsum += p.lambda;
          if (p.state != PairState::open && std::abs(p.b.p[2]) < 1e-9 * s.radius) {
            cr.active_y_min = first ? yb : std::min(cr.active_y_min, yb);
            cr.active_y_max = first ? yb : std::max(cr.active_y_max, yb);
            first = false;
          }
        }
        cr.force_centre_y = fsum > 0 ? fy / fsum : 0;
        cr.force_centre_y_current = fsum > 0 ? fy_cur / fsum : 0;
      }
      double r_in = 0, r_pole = std::numeric_limits<double>::max();
      for (const auto& p : pairs) {
        if (p.contact != k) continue;
        // the half model: every pair off the symmetry plane stands for its mirror in z < 0, and
        // the nodes on the plane carry half their force already (half the nodal area)
        cr.normal_force += 2 * p.lambda;
        cr.tangential_force += 2 * sign_t * p.tau;
        cr.lateral_friction += 2 * std::abs(p.tau_z);
        if (p.state != PairState::open) {
          ++cr.n_active;
          r_in = std::max(r_in, p.r);
        }
        if (p.state == PairState::stick) {
          ++cr.n_stick;
          cr.stick_radius = std::max(cr.stick_radius, p.r);
        }
        if (p.state == PairState::slip) ++cr.n_slip;
        if (p.r < r_pole) {
          r_pole = p.r;
          cr.peak_pressure = p.area > 0 ? p.lambda / p.area : 0;
        }
      }
      // a from the Hertz separation of the open pairs in the first ring outside the contact
      double r_out = std::numeric_limits<double>::max();
      for (const auto& p : pairs)
        if (p.contact == k && p.state == PairState::open && p.r > r_in)
          r_out = std::min(r_out, p.r);
      cr.contact_radius_nodes = 0.5 * (r_in + r_out);
      double sum = 0;
      int n = 0;
      for (const auto& p : pairs) {
        if (p.contact != k || p.state != PairState::open || p.r <= r_in ||
            p.r > r_in + 2.0 * h_target)
          continue;
        const double gap = p.g0 + relative(p, 0);
        sum += contact_radius_from_gap(p.r, std::max(0.0, gap), r_eff);
        ++n;
      }
      cr.contact_radius = n > 0 ? sum / n : cr.contact_radius_nodes;
    }
  }

  PlaneGrid sample(double x_lo, double x_hi, double y_lo, double y_hi, int nx, int ny) const {
    PlaneGrid g;
    g.x_lo = x_lo, g.x_hi = x_hi, g.y_lo = y_lo, g.y_hi = y_hi, g.nx = nx, g.ny = ny;
    const std::size_t np = std::size_t(nx) * ny;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    g.u_x.assign(np, nan), g.u_y.assign(np, nan), g.sigma_xx.assign(np, nan);
    g.tau_xy.assign(np, nan), g.von_mises.assign(np, nan);
    const double dx = (x_hi - x_lo) / nx, dy = (y_hi - y_lo) / ny;
    const FEValuesExtractors::Vector disp(0);
    for (const auto& cell : dof.active_cell_iterators()) {
      bool on_plane = false;
      for (const unsigned f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == symmetry_id)
          on_plane = true;
      if (!on_plane) continue;
      double bx0 = 1e300, bx1 = -1e300, by0 = 1e300, by1 = -1e300;
      for (const unsigned v : cell->vertex_indices()) {
        bx0 = std::min(bx0, cell->vertex(v)[0]), bx1 = std::max(bx1, cell->vertex(v)[0]);
        by0 = std::min(by0, cell->vertex(v)[1]), by1 = std::max(by1, cell->vertex(v)[1]);
      }
      const double pad = 0.1 * (bx1 - bx0 + by1 - by0);
      const int i0 = std::max(0, int(std::floor((bx0 - pad - x_lo) / dx)));
      const int i1 = std::min(nx - 1, int(std::ceil((bx1 + pad - x_lo) / dx)));
      const int j0 = std::max(0, int(std::floor((by0 - pad - y_lo) / dy)));
      const int j1 = std::min(ny - 1, int(std::ceil((by1 + pad - y_lo) / dy)));
      if (i0 > i1 || j0 > j1) continue;
      std::vector<Point<3>> units;
      std::vector<std::size_t> where;
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const std::size_t kk = std::size_t(j) * nx + i;
          if (!std::isnan(g.von_mises[kk])) continue;
          const Point<3> p(x_lo + (i + 0.5) * dx, y_lo + (j + 0.5) * dy, 0.0);
          try {
            const Point<3> u = mapping.transform_real_to_unit_cell(cell, p);
            if (GeometryInfo<3>::is_inside_unit_cell(u, 1e-9)) {
              units.push_back(GeometryInfo<3>::project_to_unit_cell(u));
              where.push_back(kk);
            }
          } catch (...) {
          }
        }
      if (units.empty()) continue;
      const Quadrature<3> qp(units);
      FEValues<3> fv(mapping, fe, qp, update_values | update_gradients);
      fv.reinit(cell);
      std::vector<Tensor<2, 3>> grads(units.size());
      std::vector<Tensor<1, 3>> vals(units.size());
      fv[disp].get_function_gradients(solution, grads);
      fv[disp].get_function_values(solution, vals);
      for (std::size_t q = 0; q < units.size(); ++q) {
        const SymmetricTensor<2, 3> st = stress_of(symmetrize(grads[q]), lambda_lame, mu_lame);
        const std::size_t kk = where[q];
        g.u_x[kk] = vals[q][0], g.u_y[kk] = vals[q][1];
        g.sigma_xx[kk] = st[0][0], g.tau_xy[kk] = st[0][1], g.von_mises[kk] = von_mises(st);
      }
    }
    return g;
  }
};

Chain3dModel::Chain3dModel(const Chain3dSettings& s, MPI_Comm communicator)
    : impl_(std::make_unique<Impl>(s, communicator)) {}
Chain3dModel::~Chain3dModel() = default;

const Chain3dResult& Chain3dModel::solve_normal() {
  impl_->res.wall_seconds = 0;
  const auto t0 = std::chrono::steady_clock::now();
  if (!impl_->built) impl_->build();
  impl_->res.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  impl_->solve_state(0.0, false);
  impl_->save_prestress();
  return impl_->res;
}

const Chain3dResult& Chain3dModel::solve_shift(double shift) {
  if (!impl_->built) throw std::logic_error("Chain3dModel::solve_shift before solve_normal");
  impl_->res.wall_seconds = 0;
  impl_->solve_state(shift, true);
  return impl_->res;
}

const Chain3dResult& Chain3dModel::solve_rotation(double theta_rel) {
  if (!impl_->built) throw std::logic_error("Chain3dModel::solve_rotation before solve_normal");
  if (impl_->s.n_beads != 2 || impl_->walls())
    throw std::invalid_argument("Chain3dModel::solve_rotation needs n_beads = 2, clamped ends");
  if (impl_->s.air_pressure != 0)
    throw std::invalid_argument("Chain3dModel::solve_rotation needs air_pressure = 0");
  impl_->res.wall_seconds = 0;
  impl_->rotation = theta_rel;
  impl_->solve_state(0.0, true);
  impl_->rotation = 0;
  return impl_->res;
}

Chain3dMarchResult Chain3dModel::march(const Chain3dMarchSettings& settings) {
  return impl_->march(settings);
}
double Chain3dModel::rotation_stiffness(unsigned bead, bool geometric) const {
  return impl_->rotation_stiffness(bead, geometric);
}

const Chain3dResult& Chain3dModel::result() const {
  return impl_->res;
}
double Chain3dModel::bead_centre(unsigned k) const {
  return impl_->centre(k);
}

void Chain3dModel::write_vtu(const std::string& path) const {
  DataOut<3> out;
  out.attach_dof_handler(impl_->dof);
  const std::vector<DataComponentInterpretation::DataComponentInterpretation> vec(
      3, DataComponentInterpretation::component_is_part_of_vector);
  out.add_data_vector(impl_->solution, std::vector<std::string>(3, "displacement"),
                      DataOut<3>::type_dof_data, vec);
  StressPostprocessor post(impl_->lambda_lame, impl_->mu_lame);
  out.add_data_vector(impl_->solution, post);
  Vector<float> bead(impl_->tria.n_active_cells());
  for (const auto& cell : impl_->tria.active_cell_iterators())
    bead(cell->active_cell_index()) = cell->material_id();
  out.add_data_vector(bead, "bead");
  out.build_patches(impl_->mapping, 1);
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  out.write_vtu(f);
}

PlaneGrid Chain3dModel::sample(double x_lo, double x_hi, double y_lo, double y_hi, int nx,
                               int ny) const {
  return impl_->sample(x_lo, x_hi, y_lo, y_hi, nx, ny);
}

} // namespace airgrain::chain
