#pragma once
// The lifetime of the 3D Galerkin chain (issue #6 deliverables 3 and 5; docs/chain.md Sec. 8b):
// the linearized elastodynamics of the prestressed chain, Chain3dModel::march.
//
// The unknown is the displacement w from the prestressed state u0 (Chain3dModel::solve_normal):
//   M w'' + (K + K_G) w = f_air   (the air load switched on at t = 0, w(0) = w'(0) = 0)
// - K: the small-strain elasticity of the prestress;
// - K_G: the initial-stress (geometric) stiffness of the prestress sigma0 = sigma(u0),
//     K_G,ij = int grad phi_i . sigma0 grad phi_j dV  (components c_i = c_j; Bathe 1996 Sec. 6.2,
//   the updated-Lagrangian linearization about a stressed state). It is the work of the
//   prestress on the quadratic part of the Green strain: the P-Delta effect by which the
//   compressed chain may buckle, and the term by which the rolling moment of a contact is taken
//   about the deformed configuration (docs/chain.md Sec. 8, rolling);
// - M: the consistent mass, rho phi_i . phi_j;
// - the contacts, one of (MarchContacts):
//   frozen: the prestress's active set frozen. Every node pair in contact at the prestress is
//     tied (all components) for the increment, the pairs apart stay free. Valid while no pair
//     opens or slips; the march reports the linear contact forces, and where they would not hold
//     (|T| > mu F_n at a contact: `yielded`);
//   active_set: every candidate node pair (those of the prestress, in contact or not) opens,
//     closes, sticks and slips at every time step, by the primal-dual active set (semi-smooth
//     Newton) of the prestress (chain_3d.h) on the effective system of the step, on the total
//     contact forces (the prestress's plus the increment's) and the total gap:
//       normal: g = g_pre + (w_b - w_a)_x >= 0, lambda >= 0, lambda g = 0;
//       tangential (along y, Mindlin's unidirectional approximation; z tied while in contact):
//         stick: (w_b - w_a)_y = its value at the previous step, |tau| <= mu lambda;
//         slip: tau = mu lambda zeta / |zeta|, zeta = tau - c (the step's relative slip),
//     with the bound mu lambda of the previous iterate (Hueber, Stadler & Wohlmuth 2008). A pair
//     that opens releases its prestress force as a load on both nodes. The tied systems are
//     solved as operators on the one base matrix (tied_operator.h), the AMG of the last tie set
//     rebuilt when a step's first solve needs 1.5 times the CG iterations of the first step's first
//     solve after the last rebuild. Every step starts from the predictor w + dt v + dt^2/2 a.
//   Both keep the stiffness linear about the prestress: the contacts are nonlinear, the bodies
//   are not (no geometric nonlinearity beyond K_G).
// The active set's gaps (ContactKinematics): linear, g = g_pre + (w_b - w_a)_x; or with finite
//   rotations, g = g_pre + (w_b - w_a)_x + dg, where dg (rigid_motion_gap_correction) takes the
//   beads' rigid motions (the centres' displacement, the rotation about z at the centre)
//   exactly, along the current centre line. The linear rotation u = theta e_z x rho moves every
//   surface point of a bead outward by R theta^2 / 2, so that the linear contacts overlap more
//   the more the beads roll, and the normal forces nearly double by the breach (docs/chain.md
//   Sec. 8e); rolling without slip keeps the mirror node pairs the material contact points, so
//   the pairs stay those of the prestress. dg enters the ties' offsets and the Signorini
//   condition, from the last iterate (a fixed point with the active set: settled also when no
//   dg moves by more than 1e-4 delta). The bodies' strains stay linear.
// Time stepping: Newmark with gamma >= 1/2 and beta = (gamma + 1/2)^2 / 4, unconditionally stable
// and, for gamma > 1/2, dissipative for the elastic waves that dt does not resolve (Hughes 1987
// Sec. 9.1.1); the effective matrix K + K_G + M / (beta dt^2) is constant, one AMG hierarchy
// serves every step (CG, it is positive definite while dt < 2 beta^(-1/2) / lambda for a growth
// rate lambda).
// The breach: from the bead centres (the Hertz 'distant points'), the overlap of contact k is
//   delta_k(t) = 2R - | c_{k+1} - c_k |,  c = the displaced centre (x, y),
// with the exact distance, so the lengthening of the links as the chain zig-zags enters (the
// forces of the linear model do not see it); t_chain is the first time a delta_k reaches 0,
// linearly interpolated between steps.
#include <array>
#include <cstddef>
#include <functional>
#include <vector>

namespace airgrain::chain {

enum class MarchContacts { frozen, active_set };
// The contact gaps of the active set: linear in the displacement about the prestress, or with
// the beads' rigid motions (centre translation, rotation about z) taken exactly along the
// current centre line (rigid_motion_gap_correction; the bodies stay linear)
enum class ContactKinematics { linear, finite_rotations };

struct Chain3dMarchResult;
struct Chain3dMarchState;

struct Chain3dMarchSettings {
  MarchContacts contacts = MarchContacts::active_set;
  unsigned max_contact_iterations = 100; // active_set: per time step
  // active_set: a step whose contacts do not settle in max_contact_iterations, or run away (a
  // gap's rigid-motion part beyond R / 20, or a force that is not finite), is done again as two
  // steps of half the size, down to time_step / 2^max_step_cuts (0: never; the cutback of
  // implicit contact codes). Outputs, checkpoints and the breach stay on the multiples of
  // time_step. A runaway at the smallest step ends the march (Chain3dMarchResult::diverged)
  unsigned max_step_cuts = 3;
  ContactKinematics kinematics = ContactKinematics::linear; // active_set only
  double time_step = 1e-6;                                  // dt [s]
  double end_time = 1e-3;                                   // [s]
  double output_interval = 1e-5;                            // [s] (a multiple of dt is used)
  double newmark_gamma = 0.6;                               // >= 1/2; beta = (gamma + 1/2)^2 / 4
  bool geometric_stiffness = true; // false: K alone (the chain without the prestress's P-Delta)
  // where K + K_G is not positive definite: also find its fastest unstable modes (LOBPCG on
  // (K + K_G, M), lowest_mode.h; about 180 block iterations for one mode at 7 beads, 4 700 for
  // three at 11 (docs/chain.md Sec. 8j), more than the march's setup, so it is asked for)
  bool unstable_mode = false;
  // how many of the lowest modes LOBPCG finds (its block holds two more: chain_3d.cc); the first
  // guesses are CG's direction and fixed-seed random vectors
  unsigned unstable_modes = 1;
  bool stop_at_breach = true;
  double after_breach = 0; // [s] marched past the breach
  // called after every step with the step number and its time (a terminal's progress display)
  std::function<void(unsigned step, double time)> progress;
  // called after every output time is recorded, with the result so far (the new output is the
  // last entry of every series): a run's CSV row as it comes, so that a march that is stopped
  // keeps what it had
  std::function<void(const Chain3dMarchResult& so_far)> output;
  // Checkpoints (vms_chain/march_checkpoint.h): `checkpoint` is called with the march's state
  // every `checkpoint_every` steps (0: never), at the last step, and when `stop_requested`
  // (polled after every step) says true; the march then returns with `interrupted` set
  std::function<void(const Chain3dMarchState& state)> checkpoint;
  unsigned checkpoint_every = 0;
  std::function<bool()> stop_requested;
  // continue from this state (a checkpoint of the same chain, mesh and march settings: dt,
  // Newmark's gamma, contacts, geometric stiffness, output interval; the end time may differ)
  // instead of from rest: the steps, outputs and figures go on as if the march had not stopped,
  // the output callback is called for the new outputs only. With contacts = active set the AMG
  // is built anew for the state's tie set, so that CG takes other iterations than the march
  // that did not stop (the same solution to the solver's tolerance); frozen is exact
  const Chain3dMarchState* resume = nullptr;
};

struct Chain3dMarchResult {
  std::vector<double> time; // output times [s], 0 first
  // [output][bead]: the centre displacement (x, y) from the undeformed bead (prestress included)
  // [m] and the rotation about z at the centre [rad]
  std::vector<std::vector<std::array<double, 2>>> centre_displacement;
  std::vector<std::vector<double>> centre_rotation;
  // [output][contact]: the overlap from the centres [m] (header), the linear model's normal and
  // tangential (along y, on bead k+1) contact forces, both halves [N]
  std::vector<std::vector<double>> overlap, normal_force, tangential_force;
  // [output][contact]: the rolling moment about z of the contact forces on bead k+1 about the
  // contact centre, reference configuration (Contact3dResult::rolling_moment) [N m]
  std::vector<std::vector<double>> rolling_moment;
  // [output][contact] (active_set; the prestress's with frozen): the node pairs in contact and
  // those of them slipping (the half model)
  std::vector<std::vector<unsigned>> active_pairs, slip_pairs;
  // active_set: the first time a contact has no pair in contact left (the beads separate in the
  // FE's own contact), and which; -1 while none
  double separation_time = -1;
  int separation_contact = -1;
  unsigned long contact_iterations = 0; // active_set: the active-set iterations of all steps
  unsigned unconverged_steps = 0;       // active_set: steps whose active set did not settle in time
                                        // (at the smallest step size max_step_cuts allows)
  unsigned cut_steps = 0;               // active_set: steps done in pieces (max_step_cuts)
  double smallest_time_step = 0;        // the smallest (sub)step taken [s]
  // active_set: the contacts ran away even at the smallest step: the march stopped after `steps`
  // steps, and no t_chain is given (breached stays false)
  bool diverged = false;
  unsigned amg_rebuilds = 0; // active_set: AMG hierarchies built after the first
  bool breached = false;
  double chain_lifetime = -1; // t_chain [s]
  int breach_contact = -1;
  bool yielded = false;   // |T| > mu F_n at a contact (the linear forces; mu = the friction)
  double yield_time = -1; // [s]
  int yield_contact = -1;
  double max_friction_ratio = 0; // the largest |T| / (mu F_n) over contacts and steps
  // Where the frozen active set stops being the contact: the largest share of a contact's
  // prestress force that its tied pairs carry in tension, and the largest rolling moment over
  // the lift-off moment a F_n / 3 of the tilted flat punch (Johnson 1985 Sec. 5.2; the cap of
  // the rigid-bead chain's elastic patch), with the first time it reaches 1
  double max_tension_fraction = 0, max_rolling_moment_ratio = 0;
  double liftoff_time = -1; // [s]
  int liftoff_contact = -1;
  // the static response w_s to the air load f with the march's stiffness: the y deflection of
  // every bead centre from the prestress [m], and the load's work f . w_s (both halves) [J].
  // It is solved by CG that stops at the first direction of negative curvature
  // (curvature_cg.h): then K + K_G is not positive definite (the prestress beyond the buckling
  // load of a mode) and there is no stable static response. Positive definite: CG converged with
  // every curvature positive and f . w_s > 0.
  bool static_solved = false;
  double static_load_work = 0;
  std::vector<double> static_deflection;
  unsigned static_iterations = 0; // CG's, to convergence or to the negative curvature
  bool static_negative_curvature = false;
  // with a negative curvature: the lowest eigenvalues lambda_1 <= lambda_2 <= ... of (K + K_G,
  // M) with the prestress's ties (lowest_mode.h, settings.unstable_modes of them), and for each
  // lambda_j < 0 sigma_j = sqrt(-lambda_j), the growth rate of an unstable mode of the
  // frozen-contact chain [1/s] (0 for lambda_j >= 0); with settings.unstable_mode only.
  // LOBPCG's lowest Ritz value only falls, so sigma_1 is a lower bound on the fastest growth rate
  // even where it stops unconverged; converged, it is an eigenvalue's, as a rule the lowest one
  // (a block of one has no guarantee: docs/chain.md Sec. 8i saw it pause at a higher one; a
  // block of k converges to the k lowest).
  struct UnstableMode {
    double eigenvalue = 0; // lambda_j [1/s^2]
    double growth_rate = 0;
    bool converged = false;
    // every bead centre's y in the mode, max |.| = 1 (the half model, u_z = 0 on z = 0, holds
    // the modes in the x-y plane only: their twins in x-z are not in it)
    std::vector<double> deflection;
  };
  std::vector<UnstableMode> unstable_modes; // ascending lambda: [0] is the fastest
  bool unstable_modes_converged = false;    // every one of them
  unsigned unstable_mode_iterations = 0;
  bool static_positive_definite() const { return static_solved && static_load_work > 0; }
  // the exponential growth rate of the largest bead |u_y - u_y(prestress)|: a least-squares fit
  // of the logarithm of its envelope over the second half of the march (up to the breach) [1/s];
  // about 0 for a bounded oscillation
  double growth_rate = 0;
  unsigned steps = 0;
  unsigned long cg_iterations = 0;
  bool linear_solver_failed = false;
  // the largest |dg| (rigid_motion_gap_correction) of a pair in contact over the overlap delta of
  // the prestress, over the steps: where it nears 1 the linear kinematics have failed
  double max_gap_correction_over_overlap = 0;
  double max_normal_force_over_prestress = 0; // the largest F_n(t) / F_n(0) of a contact
  bool interrupted = false;                   // stopped by stop_requested (after a checkpoint)
  unsigned resumed_from = 0; // the step a resumed march continued from (0: from rest)
  double setup_seconds = 0;  // the matrices, the AMG hierarchies and the static response
  double wall_seconds = 0;   // the whole march, every piece of a resumed one summed
};

// The march after a step, all it needs to go on (Chain3dMarchSettings::resume).
struct Chain3dMarchState {
  unsigned step = 0;           // steps done
  std::vector<double> w, v, a; // displacement from the prestress, velocity, acceleration
  std::vector<int> pair_state; // active_set: every candidate pair's state (open 0, stick 1, slip 2)
  std::vector<double> slip_force;   // active_set: a slipping pair's force along y on b [N]
  std::vector<double> rel_y, rel_z; // active_set: the pairs' relative tangential displacement [m]
  std::vector<double> overlap;      // the contacts' overlap from the centres at this step [m]
  std::vector<double> amplitude;    // the growth rate's samples: the largest |w_y|, per output
  double stop_time = 0;             // the time the march stops at (end time, or breach + after)
  Chain3dMarchResult so_far;        // outputs and figures to this step
  // what a resumed march must match: the model (dofs, candidate pairs, the prestress's
  // Euclidean norm, to 1e-8) and the settings (exactly)
  std::size_t n_dofs = 0, n_pairs = 0;
  double prestress_norm = 0;
  double time_step = 0, newmark_gamma = 0, output_interval = 0;
  int contacts = 0;   // MarchContacts
  int kinematics = 0; // ContactKinematics
  bool geometric_stiffness = true;
};

// Newmark's coefficients: beta = (gamma + 1/2)^2 / 4 (throws for gamma < 1/2).
struct NewmarkCoefficients {
  double gamma = 0.5, beta = 0.25;
  explicit NewmarkCoefficients(double gamma);
};

// The part of a contact node pair's gap that the linear kinematics leave out (docs/chain.md
// Sec. 8e). The pair is a material point on bead A and its mirror image on bead B, at rho_a and
// rho_b from their bead's centre in the x-y plane. From the beads' rigid motions taken exactly
// (the displaced centres c_a, c_b, the rotations theta_a, theta_b about z), the gap along the
// current centre line n = (c_b - c_a) / |c_b - c_a| is g_lin + dg, where g_lin is the linear
// model's gap along x and d_y the pair's relative y displacement (linear):
//   dg = (n_x - 1) g_lin + n_y d_y + n . (r_b - r_a),  r = (Rot(theta) - I - theta e_z x) rho.
// dg vanishes to first order in the motion. For two beads turning like gears (theta_b = -theta_a,
// centres fixed) it is R (theta_a^2 + theta_b^2) / 2 cos(phi) to second order: the linear
// rotation moves every surface point of a bead outward by R theta^2 / 2, so the linear contacts
// overlap more as the beads roll. [m]
double rigid_motion_gap_correction(const std::array<double, 2>& rho_a,
                                   const std::array<double, 2>& rho_b,
                                   const std::array<double, 2>& c_a,
                                   const std::array<double, 2>& c_b, double theta_a, double theta_b,
                                   double g_lin, double d_y);

// The overlap of two beads of radius R whose centres are `spacing` apart along x, displaced by
// du = (du_x, du_y) relative to each other: 2R - |(spacing + du_x, du_y)| [m].
double bead_pair_overlap(double radius, double spacing, const std::array<double, 2>& du);

// The slope of ln(envelope) against t by least squares over the samples with t in [t_from, t_to],
// the envelope being the running maximum of the amplitude from the first sample (so that a
// bounded oscillation gives ~0 once its peak is reached) [1/s]; 0 with fewer than 3 samples.
double exponential_growth_rate(const std::vector<double>& t, const std::vector<double>& amplitude,
                               double t_from, double t_to);

} // namespace airgrain::chain
