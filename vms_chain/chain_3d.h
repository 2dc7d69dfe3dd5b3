#pragma once
// The three-dimensional Galerkin model of the bead chain with frictional contact (DESIGN.md §3.6,
// issue #6 deliverables 1, 2, 5, 6).
//
// Geometry: N beads of radius R on the x axis, centre distance 2R - delta (delta: the overlap of
// neighbours). The plane z = 0 through the chain axis is a symmetry plane of the geometry and of
// every load used here (normal prestress, tangential shift along y, the air load along y), so the
// model is the half z >= 0: u_z = 0 on z = 0. Each bead is a deal.II half_hyper_ball with a
// SphericalManifold (manifold id = bead index) on its surface; the beads are disconnected meshes
// merged into one triangulation, refined toward every contact point until the cells there measure
// a_Hertz / cells_per_contact_radius and grading outward as h <= d / (zone * cells per a).
//
// Elasticity: small strain, isotropic, sigma = lambda tr(eps) I + 2 mu eps, FE_Q(degree)^3 with a
// MappingQ(degree).
//
// Contact: the refinement is mirror-symmetric about each contact mid-plane, so every surface node
// of bead k near the contact has its mirror image on bead k+1 (found and checked to 1e-9 R). On
// each node pair, with n = e_x:
//   normal gap g = g0 + (u_{k+1} - u_k) . e_x >= 0,  lambda >= 0,  lambda g = 0    (Signorini)
// with g0 = x_{k+1} - x_k < 0 where the undeformed beads overlap, and Coulomb friction on the
// relative tangential displacement s (from the reference state) along y:
//   stick: s = 0, |tau| <= mu lambda;  slip: tau = -mu lambda s/|s|,
// while the z component of the pair is tied (Mindlin's unidirectional-traction approximation,
// Johnson 1985 Sec. 7.2; mu = 0 leaves the pair free tangentially), or (friction_cone) on the
// tangential vector s = (s_y, s_z): stick |tau| <= mu lambda, slip tau = -mu lambda s/|s| in
// the tangent plane (the isotropic Coulomb cone). lambda, tau are the nodal
// contact forces (the consistent nodal reactions, pressure = force / lumped nodal area). Both are
// solved by the primal-dual active set / semi-smooth Newton method for Signorini and Tresca
// (Hintermueller, Ito & Kunisch 2002; Hueber, Stadler & Wohlmuth 2008) with the friction bound
// mu lambda of the previous iterate (fixed point on the bound), each linear solve by CG with
// Trilinos ML AMG.
//
// Supports (EndSupport3d): either the outer hemispheres of the two end beads are clamped (u = 0 on
// bead 0; u = (0, s, 0) on bead N-1, s = the tangential shift), so the prestress is the overlap
// delta at every contact (an end approach of (N-1) delta against the stress-free touching chain);
// or the chain stands between two rigid flat walls normal to the axis, each at the overlap delta/2
// from its end bead: the plane x = x_w is the mirror plane of a pair of beads at the overlap delta
// (same Hertz force, contact radius and peak pressure). Each surface node of an end bead near the
// wall is a node-to-plane pair with the same Signorini and Coulomb conditions (wall friction
// mu_w), the wall at the +x end moving by the shift s along y. The walls hold the chain along y
// by friction alone; while no wall pair sticks (mu_w = 0, or the load exceeds the friction of
// both walls) the y translation of the chain is pinned at the centre of bead 0. When the load
// exceeds mu_w (F_left + F_right) the chain slides: every wall pair slips against the load, and
// the chain is solved in the frame that accelerates with it (d'Alembert: the body force -rho a on
// every bead, a = (F_air - mu_w sum F_wall) / M, a fixed point like the friction bound), so that
// the pin carries nothing and each contact only the load it passes on (Chain3dResult::held).
//
// Load path: solve_normal() is the prestress with the shift 0 (all contact pairs tied
// tangentially: identical beads have no relative tangential displacement under normal load);
// solve_shift(s) then applies the shift s and the air load (pressure air_pressure on the lower
// half y < 0 of every bead surface) from that state in one monotone step (Cattaneo-Mindlin
// loading: normal first, then tangential at fixed normal approach).
//
// MPI (`mpirun -np P airgrain-chain ...`): every rank builds the same mesh and keeps the whole
// displacement; the cells are split into P parts along a z-order curve
// (GridTools::partition_triangulation_zorder), the dofs numbered part by part, and each rank
// assembles its own cells into a row-distributed Trilinos matrix (off-part rows sent to their
// owners) and the right-hand side (summed over the ranks). CG with ML AMG then runs on the
// distributed system, and the solution is gathered to every rank, where the contact active set
// and every evaluation run unchanged. With one rank the serial path is used as before.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <mpi.h>

#include "vms_chain/chain_3d_dynamics.h"

namespace airgrain::chain {

enum class EndSupport3d { clamped, walls };

struct Chain3dSettings {
  unsigned n_beads = 11;        // 2-64 clamped, 1-64 between walls
  double radius = 165e-6;       // R [m]
  double youngs_modulus = 63e9; // E [Pa]
  double poisson_ratio = 0.22;  // nu
  double overlap = 66e-9;       // delta between neighbours [m]
  double friction = 0.6;        // Coulomb mu (0: frictionless; needs n_beads = 2)
  // false: friction along y only, the pairs in contact tied along z (Mindlin's unidirectional
  // approximation, Johnson 1985 §7.2); true: the isotropic Coulomb cone in the tangent plane
  // (y, z), |tau| <= mu lambda, a slipping pair's friction force along -(its trial slip)
  bool friction_cone = false;
  unsigned degree = 1;                 // FE_Q degree and mapping degree (1 or 2)
  double cells_per_contact_radius = 4; // a_Hertz / h at the contact
  double zone_radius = 1.25;           // the uniform zone, in a_Hertz
  // the contact node pairs considered (open or closed) reach this far from the contact point,
  // in a_Hertz, and at least a_Hertz + 4 h: a rolling contact moves over the material by half
  // the beads' relative rotation times R (docs/chain.md Sec. 8e)
  double candidate_radius = 2.5;
  double air_pressure = 0; // Delta p on the lower (y < 0) half of every bead [Pa]
  // the air force along y on each bead [N] (whole bead; empty: air_pressure on every bead): bead
  // k's lower half then carries the pressure whose net force on the discrete surface is exactly
  // that force, the air flow's (Air load/model = cross flow); air_pressure stays the drive
  std::vector<double> bead_air_force;
  // The flow's traction over each whole bead (Prestress/3D/cross-flow load = traction; empty:
  // the pressure of bead_air_force or air_pressure; not both with bead_air_force): samples, each
  // a direction from the bead's centre (in the flow's mesh) and the traction of the air on the
  // bead there [Pa], and the flow's net force on the bead along x and y [N] (z is 0 by the
  // model's symmetry). The samples are mirrored through z = 0, interpolated to the model's
  // surface quadrature points by inverse-distance weighting of the 6 nearest (Shepard 1968), and
  // shifted by one uniform traction per bead so that its net force is the flow's (the flow's
  // consistent reaction; Chain3dResult::air_traction_correction reports the shift's size).
  struct BeadAirTraction {
    std::vector<std::array<double, 3>> direction, traction;
    std::array<double, 2> force{};
  };
  std::vector<BeadAirTraction> bead_air_traction;
  EndSupport3d supports = EndSupport3d::clamped;
  double wall_friction = 0.6; // Coulomb mu_w of the wall contacts (walls only; 0: frictionless)
  double density = 2500;      // rho [kg/m^3]: the inertia of a chain sliding between the walls
  double solver_tolerance = 1e-10;
  unsigned max_active_set_iterations = 60;
};

struct Contact3dResult {
  double normal_force = 0;     // F_n [N], whole contact (both halves)
  double tangential_force = 0; // F_t along y [N], on bead k+1
  // sum over the pairs of |tau_z|, both halves (friction_cone; 0 otherwise) [N]: the friction
  // across the load direction (its sum is 0 by symmetry)
  double lateral_friction = 0;
  double contact_radius = 0; // a from the Hertz gap profile just outside the contact [m]
  double contact_radius_nodes =
      0;                    // midway between the outermost node in contact and the nearest apart
  double peak_pressure = 0; // p0: nodal force / lumped area at the node on the axis [Pa]
  double stick_radius = 0;  // outermost sticking node [m]
  unsigned n_active = 0, n_stick = 0, n_slip = 0;
  // Rolling moment (bead pairs only; 0 at the walls) about z of the contact forces on bead k+1,
  // taken with the opposite sign (restoring is positive for a positive relative rotation
  // theta_{k+1} - theta_k):
  //   M_r = -sum_pairs [ (r_b - c) x f_b ]_z = sum 2 [ (y_b - c_y) lambda - (x_b - c_x) tau ]
  // with c the contact centre, the mid-point of the bead centres. `rolling_moment` uses the
  // reference positions (c, r_b undeformed: the moment of linear elasticity);
  // `rolling_moment_current` the deformed ones (r_b + u_b, c moved with the bead centres) [N m].
  double rolling_moment = 0, rolling_moment_current = 0;
  // Force centre of the normal pressure along y, sum y lambda / sum lambda, in the reference
  // (material) and in the deformed (spatial) configuration, from the contact centre [m].
  double force_centre_y = 0, force_centre_y_current = 0;
  // y extent of the pairs in contact on the symmetry plane z = 0 (reference positions) [m].
  double active_y_min = 0, active_y_max = 0;
};

struct Chain3dResult {
  std::vector<Contact3dResult> contacts; // contact k between beads k and k+1
  // walls: [0] the wall at the -x end (on bead 0), [1] at the +x end (on bead N-1); forces on the
  // bead (normal_force compressive, tangential_force along y); empty with clamped ends
  std::vector<Contact3dResult> wall_contacts;
  double air_force = 0; // the applied air load along y on the whole chain (both halves) [N]
  // bead_air_traction: per bead, |uniform shift| x area / |flow force|, the part of the net force
  // the interpolated traction misses (interpolation, and the surface integral against the
  // consistent reaction); empty otherwise
  std::vector<double> air_traction_correction;
  // bead_air_traction: per bead, int t dA (x, y) of the interpolated traction over the model's
  // surface (both halves), before the correction [N]
  std::vector<std::array<double, 2>> air_traction_integral;
  // walls: false when the walls' friction cannot hold the chain (it slides, header);
  // unbalanced_force is the force that would hold it: the pin's reaction minus M a, so that
  // air_force + the wall tangential forces + unbalanced_force = 0
  bool held = true;
  double unbalanced_force = 0;       // [N], whole chain
  double sliding_acceleration = 0;   // a of the sliding chain along y [m/s^2] (0 when held)
  bool linear_solver_failed = false; // a CG solve did not converge (converged is false then)
  // >= 0: the active set reached a state in which this bead has no sticking contact, clamp or pin
  // (free along y, a mechanism); the solve stopped there (converged is false)
  int free_bead = -1;
  // displacement (x, y) of every bead centre [m]: the 'distant points' of Hertz and Mindlin, whose
  // approach is delta - (u_x,k+1 - u_x,k) and relative tangential displacement u_y,k+1 - u_y,k
  std::vector<std::array<double, 2>> centre_displacement;
  // rotation about z at every bead centre, theta = (du_y/dx - du_x/dy) / 2 [rad]
  std::vector<double> centre_rotation;
  unsigned n_dofs = 0, n_cells = 0, n_pairs = 0;
  double contact_cell_size = 0; // cell edge at the contact [m]
  unsigned active_set_iterations = 0, cg_iterations = 0;
  bool converged = false;
  double wall_seconds = 0; // of the last solve (the mesh included in the first)
  unsigned mpi_ranks = 1;  // that shared the linear solves (header, MPI)
  // MPI: contact node pairs whose two nodes' dofs belong to different ranks (0 on one rank)
  unsigned pairs_across_ranks = 0;
};

// Stress and displacement on a regular grid of the plane z = 0; NaN outside the beads.
struct PlaneGrid {
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
  int nx = 0, ny = 0; // k = iy * nx + ix at x = x_lo + (ix + 1/2) dx, y = y_lo + (iy + 1/2) dy
  std::vector<double> u_x, u_y, sigma_xx, tau_xy, von_mises;
};

class Chain3dModel {
public:
  // Throws std::invalid_argument for settings outside the model (see chain_3d.cc).
  // `communicator`: the ranks that share the linear solves (header, MPI); MPI must be initialised
  explicit Chain3dModel(const Chain3dSettings& s, MPI_Comm communicator = MPI_COMM_WORLD);
  ~Chain3dModel();
  Chain3dModel(const Chain3dModel&) = delete;
  Chain3dModel& operator=(const Chain3dModel&) = delete;

  const Chain3dResult& solve_normal();
  const Chain3dResult& solve_shift(double shift);
  // Rolling: rigid rotations -theta_rel/2 of the clamped outer hemisphere of bead 0 and
  // +theta_rel/2 of bead N-1 about the z axes through their centres (compatible with the symmetry
  // plane), at the fixed overlap, from the prestressed state with every contact pair sticking or
  // slipping as in solve_shift (no air load). Needs n_beads = 2, clamped ends, solve_normal()
  // first.
  const Chain3dResult& solve_rotation(double theta_rel);
  // The lifetime of the prestressed chain: the linearized elastodynamics of chain_3d_dynamics.h
  // from the state of solve_normal() under the air load of the settings (switched on at t = 0).
  // Needs clamped ends and a converged solve_normal() first (solve_shift() may come between: the
  // march starts from the prestress all the same). MPI: the matrices and the AMG are distributed
  // like the prestress's, the march's vectors replicated (replicated_operator.h); every rank runs
  // the same steps, and a stop request stops all ranks at the same step.
  Chain3dMarchResult march(const Chain3dMarchSettings& settings);
  // The march's stiffness for a unit rigid rotation w of bead k about the z axis through its
  // centre, w^T (K + K_G) w (geometric = true) or w^T K w, both halves [N m / rad], the bead
  // alone (no contact ties). K w = 0 for a rigid motion, so this is the prestress's geometric
  // stiffness: by the virial theorem int (sigma0_xx + sigma0_yy) dV = sum x . f, i.e. -F_n d for
  // an inner bead between two contacts d apart (docs/chain.md Sec. 8b). After solve_normal().
  double rotation_stiffness(unsigned bead, bool geometric = true) const;
  const Chain3dResult& result() const;
  double bead_centre(unsigned k) const;
  // Displacement, sigma_xx, tau_xy, von Mises, bead index.
  void write_vtu(const std::string& path) const;
  PlaneGrid sample(double x_lo, double x_hi, double y_lo, double y_hi, int nx, int ny) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace airgrain::chain
