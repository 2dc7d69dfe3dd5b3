#include "vms_chain/chain_parameters.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <cstdio>

#include "core/parameters.h"

namespace airgrain::chain {

using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

namespace {
std::string text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}
std::vector<double> doubles(const std::string& list) {
  return dealii::Utilities::string_to_double(dealii::Utilities::split_string_list(list));
}
} // namespace

void ChainParameters::declare(ParameterHandler& prm) {
  prm.enter_subsection("Run");
  prm.declare_entry("mode", "chain", Patterns::Selection("chain|accuracy study|lifetime sweep"),
                    "chain: prestress (Galerkin bead, stress pictures) then the breakage under the "
                    "air load; accuracy study: Hertz error and wall time against the contact "
                    "resolution and element degree; lifetime sweep: t_chain against Delta p and "
                    "against the overlap");
  prm.leave_subsection();

  prm.enter_subsection("Chain");
  prm.declare_entry("number of beads", "11", Patterns::Integer(1, 1000), "N (paper: 11)");
  prm.declare_entry("diameter", "330e-6", Patterns::Double(1e-7), "Bead diameter sigma [m]");
  prm.declare_entry("overlap", "6.6e-8", Patterns::Double(0),
                    "delta, initial overlap of neighbouring beads [m] (not given in the paper; "
                    "default 2e-4 sigma)");
  prm.declare_entry("end supports", "fixed beads", Patterns::Selection("fixed beads|walls"),
                    "fixed beads: an immobile bead at each end, overlapping as the others; walls: "
                    "rigid flat glass walls at the overlap carrying the same Hertz force");
  prm.leave_subsection();

  prm.enter_subsection("Material");
  prm.declare_entry("density", "2500", Patterns::Double(1), "[kg/m^3] (Table I, corrected)");
  prm.declare_entry("youngs modulus", "63e9", Patterns::Double(1e3), "E [Pa]");
  prm.declare_entry("poisson ratio", "0.22", Patterns::Double(0, 0.49), "nu");
  prm.leave_subsection();

  prm.enter_subsection("Galerkin");
  prm.declare_entry("degree", "2", Patterns::Integer(1, 4), "Lagrange element degree");
  prm.declare_entry("global refinements", "2", Patterns::Integer(0, 6),
                    "Uniform refinements of the quarter-disc meridian mesh");
  prm.declare_entry("cells per contact radius", "16", Patterns::Double(1, 256),
                    "Local refinement toward the contact until cells measure a_Hertz / this");
  prm.declare_entry("refinement radius", "2", Patterns::Double(1, 20),
                    "Refined zone around the contact point, in units of a_Hertz");
  prm.declare_entry("solver tolerance", "1e-11", Patterns::Double(1e-16, 1e-3),
                    "Relative residual of each AMG-preconditioned CG solve");
  prm.leave_subsection();

  prm.enter_subsection("Air load");
  prm.declare_entry("pressure difference", "20", Patterns::Double(0),
                    "Delta p on the lower side of the chain above ambient [Pa] (paper: 20); "
                    "applied as the prescribed pressure load Delta p pi R^2 per bead, or as the "
                    "pressure difference that drives the air flow (model = flow)");
  prm.declare_entry("model", "prescribed", Patterns::Selection("prescribed|flow|cross flow"),
                    "prescribed: Delta p pi R^2 on every bead, across the chain (+y); flow: the "
                    "steady air flow along the chain axis, the chain on the axis of a tube, solved "
                    "by the SUPG/PSPG-stabilized axisymmetric Navier-Stokes model "
                    "(vms_chain/axisymmetric_flow.h), driven by Delta p between the tube's inlet "
                    "and outlet; the pressure + shear force on each bead loads the breakage stage "
                    "(along the chain axis); cross flow: the steady 3D air flow across the chain "
                    "(the paper's Fig. 4 a), the chain in a channel from y = -L_in to y = +L_out "
                    "driven by Delta p between those planes, solved by Taylor-Hood P2-P1 Stokes or "
                    "Navier-Stokes on a CGAL tetrahedral mesh (vms_chain/cross_flow.h); the "
                    "pressure + viscous force on each bead (all 3 components, constant in time) "
                    "loads the breakage stage");
  prm.enter_subsection("Flow");
  prm.declare_entry("tube radius", "2", Patterns::Double(1.2, 1000),
                    "Radius of the tube around the chain, in bead radii");
  prm.declare_entry("neck radius", "0.3", Patterns::Double(0.01, 0.6),
                    "Radius of the solid neck that fills the cusp between touching beads, in "
                    "bead radii (above the overlap's contact radius sqrt(R delta))");
  prm.declare_entry("inlet length", "1", Patterns::Double(1, 1000),
                    "Tube length from the first bead centre to the inlet, in tube radii");
  prm.declare_entry("outlet length", "1", Patterns::Double(1, 1000),
                    "Tube length from the last bead centre to the outlet, in tube radii");
  prm.declare_entry("cells per half circle", "32", Patterns::Integer(8, 512),
                    "Cells along half a bead outline (a multiple of 4)");
  prm.declare_entry("degree", "2", Patterns::Integer(1, 3), "Q_k, equal order for u and p");
  prm.declare_entry("air density", "1.2", Patterns::Double(0), "rho [kg/m^3] (paper Table II)");
  prm.declare_entry("air viscosity", "1.82e-5", Patterns::Double(0), "mu [Pa s] (paper Table II)");
  prm.declare_entry("continuation steps", "1", Patterns::Integer(1, 100),
                    "Load steps on Delta p (a failed step is retried with half the increment)");
  prm.declare_entry("linear solver", "gmres ilu", Patterns::Selection("gmres ilu|gmres amg|direct"),
                    "GMRES with Trilinos ILU(2) or ML AMG, or the direct Amesos KLU solve; GMRES "
                    "falls back to the direct solve when it does not converge");
  prm.leave_subsection();
  prm.enter_subsection("Cross flow");
  prm.declare_entry("equations", "stokes", Patterns::Selection("stokes|navier-stokes"),
                    "stokes: Re = 0; navier-stokes: the convective term by Picard iteration (air "
                    "density and viscosity: Air load/Flow); the steady solve converges only up to "
                    "about 1 Pa on the default mesh, the time-dependent one (time scheme = bdf2) "
                    "reaches 20 Pa (docs/chain.md §7b)");
  prm.declare_entry("time scheme", "steady", Patterns::Selection("steady|bdf2"),
                    "steady: one steady solve (continuation, Picard, Newton); bdf2: the "
                    "time-dependent flow from the initial state to the end time (BDF2, the "
                    "advection extrapolated, SUPG), the bead forces averaged over the last part "
                    "of it (average from)");
  prm.declare_entry("time step", "2e-6", Patterns::Double(1e-12),
                    "dt of the time-dependent solve [s] (implicit: no stability limit, the "
                    "Courant number max |u| dt / h_K is reported); the first pseudo time step of "
                    "the pseudo-transient steady solve");
  prm.declare_entry("end time", "1e-3", Patterns::Double(1e-12),
                    "Air time simulated by the time-dependent solve [s]");
  prm.declare_entry("average from", "0.5", Patterns::Double(0, 1),
                    "The bead forces that load the chain are the mean over the steps with "
                    "t >= average from x end time");
  prm.declare_entry("stabilization", "supg", Patterns::Selection("supg|none"),
                    "Time-dependent Navier-Stokes: the residual-based streamline-upwind "
                    "Petrov-Galerkin term (vms_chain/cross_flow.h) or the plain Galerkin form");
  prm.declare_entry("backflow stabilization", "1", Patterns::Double(0, 10),
                    "beta of the outlet backflow stabilization (Navier-Stokes; Esmaily-Moghadam "
                    "et al. 2011): (beta rho/2) |min(u.n, 0)| u.v on the traction-free outlet "
                    "where air re-enters; energy-stable for beta >= 1, 0 switches it off");
  prm.declare_entry("advection form", "convective",
                    Patterns::Selection("skew-symmetric|convective"),
                    "Time-dependent Navier-Stokes: the convective form (w.grad)u, or Temam's "
                    "skew-symmetric form with (rho/2)(div w) u.v added (energy-neutral in the "
                    "volume; on the 3-bead case of docs/chain.md §7c it blows up sooner, at the "
                    "inlet corner)");
  prm.declare_entry("inlet pressure", "static", Patterns::Selection("static|total"),
                    "Time-dependent Navier-Stokes: Delta p is the static pressure on the inlet, "
                    "or the total pressure p + rho/2 |u|^2 of the entering air (a plenum at rest "
                    "below the bed; energy-stable inlet, docs/chain.md §7c)");
  prm.declare_entry("blow-up speed", "20", Patterns::Double(0),
                    "Time-dependent Navier-Stokes: the run stops as unstable (exit 3) when max "
                    "|u| exceeds this many Bernoulli speeds sqrt(2 Delta p / rho); 0: never");
  prm.declare_entry("load in time", "mean", Patterns::Selection("mean|history"),
                    "Time-dependent solve: the breakage stage is loaded by the bead forces' mean "
                    "over the averaging window (constant), or by their history from t = 0 (the "
                    "air accelerating after Delta p is switched on; linear between the steps, the "
                    "last value after the end time); the run reports t_chain for both");
  prm.declare_entry("initial state", "rest", Patterns::Selection("rest|stokes"),
                    "Time-dependent and pseudo-transient solves: the air at rest with the "
                    "pressure difference switched on at t = 0, or the Stokes flow of the full "
                    "load");
  prm.declare_entry(
      "inlet length", "2", Patterns::Double(0.6, 100),
      "Distance from the chain axis to the inlet plane y = -L_in, in diameters sigma");
  prm.declare_entry("outlet length", "2", Patterns::Double(0.6, 100),
                    "Distance from the chain axis to the outlet plane y = +L_out, in diameters");
  prm.declare_entry("half width", "1", Patterns::Double(0.6, 100),
                    "Side walls at z = +-W, W in diameters");
  prm.declare_entry("end gap", "0.5", Patterns::Double(0.1, 100),
                    "Gap between an end bead's surface and the end wall x = x_lo, x_hi, in "
                    "diameters");
  prm.declare_entry("side walls", "slip", Patterns::Selection("slip|no slip"),
                    "z = +-W: slip (u_z = 0, no shear: the mirror images make a sheet of parallel "
                    "chains spaced 2W) or no-slip");
  prm.declare_entry("end walls", "slip", Patterns::Selection("slip|no slip"),
                    "x = x_lo, x_hi: slip (u_x = 0) or no-slip");
  prm.declare_entry("neck radius", "0.3", Patterns::Double(0.01, 0.6),
                    "Radius of the solid neck that fills the cusp between touching beads, in bead "
                    "radii (as Air load/Flow/neck radius)");
  prm.declare_entry("bead cell size", "0.3", Patterns::Double(0.02, 2),
                    "Target tetrahedron edge on the beads, in bead radii");
  prm.declare_entry("far cell size", "1.5", Patterns::Double(0.05, 20),
                    "Largest tetrahedron edge, away from the beads, in bead radii");
  prm.declare_entry("size growth", "0.4", Patterns::Double(0, 10),
                    "Growth of the cell size per unit distance from the nearest bead");
  prm.declare_entry("picard iterations", "40", Patterns::Integer(1, 500),
                    "Most nonlinear iterations per load level (navier-stokes); the run fails "
                    "(exit 3) above");
  prm.declare_entry("picard tolerance", "1e-6", Patterns::Double(1e-14, 1e-1),
                    "Relative change of the velocity between iterates at convergence");
  prm.declare_entry("continuation steps", "3", Patterns::Integer(1, 50),
                    "Load levels of the Navier-Stokes solve, Delta p r^-(K-1), ..., Delta p (from "
                    "the Stokes solution at the lowest); each: one Picard step, then Newton");
  prm.declare_entry("continuation ratio", "5", Patterns::Double(1, 1000),
                    "r, the load ratio between continuation levels");
  prm.declare_entry("steady method", "continuation",
                    Patterns::Selection("continuation|pseudo-transient"),
                    "Steady Navier-Stokes: continuation on the load with Picard then Newton steps "
                    "(converges up to about 1 Pa on the paper's chain), or pseudo-transient "
                    "continuation: backward-Euler steps in a pseudo time, Newton-linearized, the "
                    "pseudo time step growing as the steady residual falls from the first one, "
                    "Cross flow/time step (vms_chain/cross_flow.h; reaches 20 Pa, docs/chain.md "
                    "§7d)");
  prm.declare_entry("steady tolerance", "1e-8", Patterns::Double(1e-14, 1e-1),
                    "Pseudo-transient: converged when the steady residual is below this times "
                    "that of the initial state");
  prm.declare_entry("pseudo steps", "200", Patterns::Integer(1, 100000),
                    "Pseudo-transient: most pseudo time steps; the run fails (exit 3) above");
  prm.declare_entry("largest pseudo time step", "1e-2", Patterns::Double(1e-12),
                    "Pseudo-transient: the pseudo time step never exceeds this [s]");
  prm.leave_subsection();
  prm.leave_subsection();

  prm.enter_subsection("Friction");
  prm.declare_entry("law", "velocity weakening",
                    Patterns::Selection("velocity weakening|coulomb|none"),
                    "velocity weakening: Eq. (1), mu_c = mu_d + (mu_s - mu_d) exp(-C V_rel); "
                    "coulomb: constant mu_s; none: frictionless");
  prm.declare_entry("static friction", "0.6", Patterns::Double(0), "mu_s");
  prm.declare_entry("dynamic friction", "0.47", Patterns::Double(0), "mu_d");
  prm.declare_entry("decay coefficient", "10", Patterns::Double(0), "C of Eq. (1) [s/m]");
  prm.declare_entry("bead rotation", "free", Patterns::Selection("free|locked|elastic patch"),
                    "free: rigid spheres that roll on each other at no cost; locked: the limit of "
                    "contacts whose finite patch resists rolling (beads only translate); elastic "
                    "patch: an elastic-plastic rolling spring at every bead-bead contact, "
                    "k_r = factor (4/3) E* a^3 (the tilted flat punch held in place), capped at "
                    "M_max = c a F_n (docs/chain.md Sec. 4)");
  prm.declare_entry("rolling stiffness factor", "1", Patterns::Double(0),
                    "elastic patch: k_r in units of (4/3) E* a^3 at the initial overlap (1: the "
                    "flat punch, which the 3D Galerkin contact gives, docs/chain.md Sec. 8)");
  prm.declare_entry("rolling limit coefficient", "0.333333333333", Patterns::Double(0),
                    "elastic patch: c of the cap M_max = c a F_n of the current overlap (1/3: "
                    "lift-off of the tilted flat punch; 0: no cap)");
  prm.declare_entry("rolling friction", "0", Patterns::Double(0),
                    "mu_r of granular/'s constant-torque rolling resistance (0: off)");
  prm.leave_subsection();

  prm.enter_subsection("Time");
  prm.declare_entry("time step", "5e-8", Patterns::Double(1e-15), "dt [s] (paper: 5e-8)");
  prm.declare_entry("end time", "1e-2", Patterns::Double(0), "Longest simulated time [s]");
  prm.declare_entry("output interval", "2e-5", Patterns::Double(1e-12),
                    "Interval of the displacement history [s]");
  prm.declare_entry("after breach", "2e-4", Patterns::Double(0),
                    "Time simulated past the breach [s]");
  prm.declare_entry("accept unsafe time step", "false", Patterns::Bool(),
                    "Run even when dt exceeds the Verlet limit of the prestressed chain");
  prm.leave_subsection();

  prm.enter_subsection("Fine and coarse");
  prm.declare_entry("contact modulus", "galerkin", Patterns::Selection("galerkin|hertz"),
                    "Contact modulus of the breakage stage: from the Galerkin bead's load at the "
                    "overlap (F_FE / F_Hertz times E*), or Hertz's");
  prm.declare_entry("compare with hertz chain", "true", Patterns::Bool(),
                    "Also run the same chain with the Hertz-Mindlin laws of granular/ and report "
                    "both lifetimes and wall times");
  prm.leave_subsection();

  prm.enter_subsection("Prestress");
  prm.declare_entry("model", "axisymmetric", Patterns::Selection("axisymmetric|3d"),
                    "axisymmetric: one bead between two rigid frictionless planes (exact for the "
                    "frictionless straight chain; then the breakage stage). 3d: the N beads in 3D "
                    "with Coulomb friction (static friction mu_s) between neighbours, held at the "
                    "ends as 3D/end supports says, the air load Delta p on the lower half "
                    "of every bead (with Air load/model = cross flow: the pressure there whose "
                    "net force is the flow's force on that bead), and the fine-against-coarse "
                    "stiffness of two beads (no rigid-bead breakage stage: 3D/Lifetime marches "
                    "the 3D chain itself)");
  prm.enter_subsection("3D");
  prm.declare_entry("end supports", "clamped", Patterns::Selection("clamped|walls"),
                    "clamped: the outer hemispheres of the two end beads held fixed; walls: two "
                    "rigid flat walls normal to the chain, each at the overlap delta/2 from its "
                    "end bead (the mirror plane of a bead pair, so every contact carries the same "
                    "Hertz force), with Signorini contact and the beads' static friction mu_s; "
                    "the walls hold the chain along y by friction alone, and run.json says "
                    "whether they do (3d_walls_hold). Chain/end supports is the breakage stage's");
  prm.declare_entry("cross-flow load", "bead force", Patterns::Selection("bead force|traction"),
                    "with Air load/model = cross flow, how the flow loads the 3D chain. bead "
                    "force: each bead's lower half carries the uniform pressure whose net force "
                    "is the flow's force on that bead along y. traction: the flow's traction "
                    "(pressure and viscous stress) over the whole bead surface, interpolated from "
                    "the flow mesh's bead faces and corrected by one uniform traction per bead so "
                    "that the net force is the flow's along x and y (docs/chain.md Sec. 8)");
  prm.declare_entry("friction", "along y", Patterns::Selection("along y|isotropic cone"),
                    "along y: Coulomb friction on the tangential displacement along y (the air "
                    "load's direction), every pair in contact tied along z (Mindlin's "
                    "unidirectional-traction approximation, Johnson 1985 Sec. 7.2); isotropic "
                    "cone: |tau| <= mu lambda on the tangential vector (y, z), a slipping pair's "
                    "friction against its slip in the tangent plane (docs/chain.md Sec. 8)");
  prm.declare_entry("degree", "1", Patterns::Integer(1, 2), "FE_Q degree (and mapping degree)");
  prm.declare_entry("cells per contact radius", "2", Patterns::Double(1, 64),
                    "a_Hertz / h at the contacts (the refinement halves cells, so h snaps to a "
                    "power of two of the coarse size)");
  prm.declare_entry("zone radius", "1.25", Patterns::Double(0.5, 10),
                    "the uniform zone around each contact point, in a_Hertz; the cells grow "
                    "linearly beyond it");
  prm.declare_entry("candidate radius", "2.5", Patterns::Double(1.5, 20),
                    "the contact node pairs that may open and close reach this far from each "
                    "contact point, in a_Hertz (and at least a_Hertz + 4 h). A rolling contact "
                    "moves over the beads' surfaces by R |theta_b - theta_a| / 2: the lifetime "
                    "march needs about 4 by the breach (Sec. 8e)");
  prm.declare_entry("study resolutions", "1:1, 1:2, 1:4, 2:1, 2:2",
                    Patterns::List(Patterns::Anything()),
                    "Accuracy study with model = 3d: degree:cells per contact radius, two beads");
  prm.enter_subsection("Lifetime");
  prm.declare_entry(
      "march", "false", Patterns::Bool(),
      "The 3D chain's own lifetime: the linearized elastodynamics of the "
      "prestressed chain, M w'' + (K + K_G) w = f_air, with the prestress's "
      "initial-stress matrix K_G, the contacts as `contacts` says, Newmark in time "
      "from rest; the breach from the exact distance of the displaced bead centres "
      "(docs/chain.md Sec. 8b, 8c). Clamped ends; with MPI the solves are shared by the "
      "ranks");
  prm.declare_entry("contacts", "active set", Patterns::Selection("active set|frozen"),
                    "active set: every contact node pair opens, closes, sticks and slips at every "
                    "time step (the prestress's primal-dual active set on the step's effective "
                    "system, Sec. 8c); frozen: the pairs in contact at the prestress stay tied "
                    "in all components (valid while none opens or slips; the march reports where "
                    "that ends, Sec. 8b)");
  prm.declare_entry("contact kinematics", "finite rotations",
                    Patterns::Selection("linear|finite rotations"),
                    "contacts = active set: finite rotations: the beads' rigid motions (centre "
                    "translation, rotation about z) taken exactly in every pair's gap, along the "
                    "current centre line, so that the contact forces follow the overlap of the "
                    "centres (Sec. 8e; the bodies stay linear); linear: the gaps linear in the "
                    "displacement about the prestress, along x (the linear rotation moves every "
                    "surface point outward by R theta^2 / 2, and the forces nearly double by the "
                    "breach). contacts = frozen is always linear");
  prm.declare_entry("contact iterations", "100", Patterns::Integer(1, 1000),
                    "contacts = active set: the most active-set iterations per time step (a step "
                    "that does not settle in them is cut back, see step cuts; at the smallest "
                    "step it is counted and the march goes on; the step at the breach, where "
                    "every pair opens, takes up to about 65 with finite rotations)");
  prm.declare_entry("step cuts", "3", Patterns::Integer(0, 10),
                    "contacts = active set: a step whose contacts do not settle in the contact "
                    "iterations, or run away (a gap's rigid-motion part beyond R/20, about 0.3 "
                    "rad of rotation, or a force that is not finite), is done again as two steps "
                    "of half the size, down to "
                    "time step / 2^(step cuts); 0: never. Outputs, checkpoints and the breach stay "
                    "on the multiples of the time step. A runaway at the smallest step ends the "
                    "run with exit code 3 and no t_chain");
  prm.declare_entry("checkpoint interval", "10", Patterns::Integer(0),
                    "steps between the march's checkpoints (checkpoints/, the newest two kept; "
                    "one is also written at the march's end and on SIGINT/SIGTERM); continue "
                    "with --restart DIR, optionally --set \"Prestress/3D/Lifetime/end time=T\"; "
                    "0: none");
  prm.declare_entry("time step", "1e-6", Patterns::Double(0), "dt of the march [s]");
  prm.declare_entry("end time", "1e-3", Patterns::Double(0),
                    "the march's last time, if no contact breaches before [s]");
  prm.declare_entry("output interval", "1e-5", Patterns::Double(0),
                    "time between the rows of lifetime_3d.csv [s]");
  prm.declare_entry("newmark gamma", "0.6", Patterns::Double(0.5, 1),
                    "Newmark's gamma, beta = (gamma + 1/2)^2 / 4: 0.5 conserves energy, above it "
                    "damps the elastic waves that dt does not resolve");
  prm.declare_entry("geometric stiffness", "true", Patterns::Bool(),
                    "include the initial-stress matrix K_G of the prestress (false: the "
                    "linear elastic chain, without the P-Delta effect of its compression)");
  prm.declare_entry("unstable mode", "false", Patterns::Bool(),
                    "where the prestressed chain is past a buckling load (K + K_G not positive "
                    "definite, which the static response finds by CG's first negative "
                    "curvature), also find the fastest unstable mode of the frozen-contact chain "
                    "by LOBPCG on (K + K_G, M), whatever its shape: its growth rate "
                    "sqrt(-lambda_min) and every bead's deflection in it (run.json, "
                    "unstable_mode_3d.csv; about 180 AMG-preconditioned block iterations for "
                    "one mode at 7 beads, 4700 for three at 11, docs/chain.md Sec. 8i, 8j)");
  prm.declare_entry("unstable modes", "1", Patterns::Integer(1, 16),
                    "with unstable mode = true: how many of the lowest modes of (K + K_G, M) "
                    "LOBPCG finds (1: the fastest). Its block holds two more, from fixed-seed "
                    "random guesses beside CG's direction, which make it converge to the "
                    "lowest and faster (docs/chain.md Sec. 8j); run.json and unstable_mode_3d.csv "
                    "give each mode's growth rate, symmetry and shape");
  prm.declare_entry("compare with rigid beads", "true", Patterns::Bool(),
                    "also march the same chain as rigid beads in granular/ (the N - 2 inner "
                    "beads between two fixed beads, the same air load), rotation free and with "
                    "the elastic patch, and report their lifetimes and wall times");
  prm.leave_subsection();
  prm.leave_subsection();
  prm.leave_subsection();

  prm.enter_subsection("Study");
  prm.declare_entry("cells per contact radius", "4, 8, 16, 32", Patterns::List(Patterns::Double(1)),
                    "Accuracy study: contact resolutions");
  prm.declare_entry("degrees", "1, 2", Patterns::List(Patterns::Integer(1, 4)),
                    "Accuracy study: element degrees");
  prm.declare_entry("pressure differences", "2, 5, 10, 20, 40, 80, 160",
                    Patterns::List(Patterns::Double(0)), "Lifetime sweep: Delta p [Pa]");
  prm.declare_entry("overlaps", "1e-5, 3e-5, 1e-4, 2e-4, 5e-4, 1e-3",
                    Patterns::List(Patterns::Double(0)), "Lifetime sweep: overlap / sigma");
  prm.leave_subsection();
}

void ChainParameters::parse(ParameterHandler& prm, const std::string& file) {
  source_file = file;
  prm.enter_subsection("Run");
  const std::string m = prm.get("mode");
  mode = m == "chain"
             ? ChainMode::chain
             : (m == "accuracy study" ? ChainMode::accuracy_study : ChainMode::lifetime_sweep);
  prm.leave_subsection();

  prm.enter_subsection("Material");
  dynamics.material.density = prm.get_double("density");
  dynamics.material.youngs_modulus = prm.get_double("youngs modulus");
  dynamics.material.poisson_ratio = prm.get_double("poisson ratio");
  prm.leave_subsection();

  prm.enter_subsection("Chain");
  dynamics.n_beads = prm.get_integer("number of beads");
  dynamics.diameter = prm.get_double("diameter");
  dynamics.overlap = prm.get_double("overlap");
  dynamics.supports =
      prm.get("end supports") == "walls" ? EndSupport::walls : EndSupport::fixed_beads;
  if (!(dynamics.overlap > 0) || !(dynamics.overlap < 0.01 * dynamics.diameter))
    reject_parameter(file, "Chain/overlap", text(dynamics.overlap),
                     "0 < overlap < 0.01 diameter (Hertz needs a << R)");
  prm.leave_subsection();

  bead.radius = 0.5 * dynamics.diameter;
  bead.youngs_modulus = dynamics.material.youngs_modulus;
  bead.poisson_ratio = dynamics.material.poisson_ratio;
  bead.approach = 0.5 * dynamics.overlap;
  prm.enter_subsection("Galerkin");
  bead.degree = prm.get_integer("degree");
  bead.global_refinements = prm.get_integer("global refinements");
  bead.cells_per_contact_radius = prm.get_double("cells per contact radius");
  bead.refinement_radius = prm.get_double("refinement radius");
  bead.solver_tolerance = prm.get_double("solver tolerance");
  prm.leave_subsection();

  prm.enter_subsection("Air load");
  dynamics.pressure_difference = prm.get_double("pressure difference");
  const std::string air_model = prm.get("model");
  air_load = air_model == "flow"         ? AirLoadModel::flow
             : air_model == "cross flow" ? AirLoadModel::cross_flow
                                         : AirLoadModel::prescribed;
  prm.enter_subsection("Flow");
  {
    const double r = 0.5 * dynamics.diameter, spacing = dynamics.diameter - dynamics.overlap;
    flow = AxisymmetricFlowSettings{};
    flow.bead_centres.clear();
    for (int i = 0; i < dynamics.n_beads; ++i)
      flow.bead_centres.push_back((i - 0.5 * (dynamics.n_beads - 1)) * spacing);
    flow.bead_radius = r;
    flow.tube_radius = prm.get_double("tube radius") * r;
    flow.neck_radius = prm.get_double("neck radius") * r;
    flow.upstream_length = prm.get_double("inlet length") * flow.tube_radius;
    flow.downstream_length = prm.get_double("outlet length") * flow.tube_radius;
    flow.cells_per_half_circle = unsigned(prm.get_integer("cells per half circle"));
    if (flow.cells_per_half_circle % 4)
      reject_parameter(file, "Air load/Flow/cells per half circle",
                       text(flow.cells_per_half_circle), "a multiple of 4");
    flow.degree = unsigned(prm.get_integer("degree"));
    flow.density = prm.get_double("air density");
    flow.viscosity = prm.get_double("air viscosity");
    flow.drive = FlowDrive::pressure_drop;
    flow.inlet_pressure = dynamics.pressure_difference;
    flow.continuation_steps = unsigned(prm.get_integer("continuation steps"));
    const std::string ls = prm.get("linear solver");
    flow.linear_solver = ls == "direct"      ? FlowLinearSolver::direct
                         : ls == "gmres amg" ? FlowLinearSolver::gmres_amg
                                             : FlowLinearSolver::gmres_ilu;
    const double a_overlap = std::sqrt(r * r - 0.25 * spacing * spacing);
    if (air_load == AirLoadModel::flow && flow.neck_radius <= a_overlap)
      reject_parameter(file, "Air load/Flow/neck radius", text(flow.neck_radius / r),
                       "above the overlap's contact radius " + text(a_overlap / r) +
                           " (in bead radii)");
  }
  prm.leave_subsection();
  prm.enter_subsection("Cross flow");
  {
    // The chain along x centred at the origin, the flow along +y, the channel around it.
    const double r = 0.5 * dynamics.diameter, sigma = dynamics.diameter;
    const double spacing = dynamics.diameter - dynamics.overlap;
    CrossFlowSettings& c = cross_flow;
    c = CrossFlowSettings{};
    CrossFlowGeometry& g = c.geometry;
    g.centres.clear();
    for (int i = 0; i < dynamics.n_beads; ++i)
      g.centres.push_back({(i - 0.5 * (dynamics.n_beads - 1)) * spacing, 0.0, 0.0});
    g.bead_radius = r;
    g.neck_radius = dynamics.n_beads > 1 ? prm.get_double("neck radius") * r : 0.0;
    const double end_gap = prm.get_double("end gap") * sigma;
    g.x_lo = g.centres.front()[0] - r - end_gap, g.x_hi = g.centres.back()[0] + r + end_gap;
    g.y_lo = -prm.get_double("inlet length") * sigma,
    g.y_hi = prm.get_double("outlet length") * sigma;
    g.z_lo = -prm.get_double("half width") * sigma, g.z_hi = -g.z_lo;
    g.bead_size = prm.get_double("bead cell size") * r;
    g.far_size = prm.get_double("far cell size") * r;
    g.growth = prm.get_double("size growth");
    if (g.far_size < g.bead_size)
      reject_parameter(file, "Air load/Cross flow/far cell size", text(g.far_size / r),
                       "at least the bead cell size " + text(g.bead_size / r) + " (in bead radii)");
    c.density = flow.density, c.viscosity = flow.viscosity; // Air load/Flow/air density, viscosity
    c.stokes = prm.get("equations") == "stokes";
    c.drive = CrossFlowDrive::pressure_drop;
    c.inlet_pressure = dynamics.pressure_difference;
    c.slip_side_walls = prm.get("side walls") == "slip";
    c.slip_end_walls = prm.get("end walls") == "slip";
    c.max_picard_iterations = unsigned(prm.get_integer("picard iterations"));
    c.picard_tolerance = prm.get_double("picard tolerance");
    c.continuation_steps = unsigned(prm.get_integer("continuation steps"));
    c.continuation_ratio = prm.get_double("continuation ratio");
    c.steady_method = prm.get("steady method") == "pseudo-transient"
                          ? CrossFlowSteadyMethod::pseudo_transient
                          : CrossFlowSteadyMethod::continuation;
    c.steady_tolerance = prm.get_double("steady tolerance");
    c.max_pseudo_steps = unsigned(prm.get_integer("pseudo steps"));
    c.max_pseudo_time_step = prm.get_double("largest pseudo time step");
    c.time_scheme =
        prm.get("time scheme") == "bdf2" ? CrossFlowTimeScheme::bdf2 : CrossFlowTimeScheme::steady;
    c.time_step = prm.get_double("time step");
    c.end_time = prm.get_double("end time");
    c.average_from = prm.get_double("average from");
    c.supg = prm.get("stabilization") == "supg";
    c.start_from_stokes = prm.get("initial state") == "stokes";
    c.backflow_stabilization = prm.get_double("backflow stabilization");
    c.blow_up_speed = prm.get_double("blow-up speed");
    c.skew_symmetric_advection = prm.get("advection form") == "skew-symmetric";
    c.inlet_total_pressure = prm.get("inlet pressure") == "total";
    if (air_load == AirLoadModel::cross_flow && !c.stokes &&
        c.time_scheme == CrossFlowTimeScheme::steady &&
        c.steady_method == CrossFlowSteadyMethod::pseudo_transient &&
        !(c.time_step <= c.max_pseudo_time_step))
      reject_parameter(file, "Air load/Cross flow/time step", text(c.time_step),
                       "at most the largest pseudo time step " + text(c.max_pseudo_time_step) +
                           " s (pseudo-transient: the first pseudo time step)");
    cross_flow_load_in_time = prm.get("load in time") == "history";
    if (air_load == AirLoadModel::cross_flow && cross_flow_load_in_time &&
        c.time_scheme != CrossFlowTimeScheme::bdf2)
      reject_parameter(file, "Air load/Cross flow/load in time", "history",
                       "mean unless time scheme = bdf2 (a steady flow has no history)");
    if (air_load == AirLoadModel::cross_flow && c.time_scheme == CrossFlowTimeScheme::bdf2 &&
        !(c.time_step <= c.end_time))
      reject_parameter(file, "Air load/Cross flow/time step", text(c.time_step),
                       "at most the end time " + text(c.end_time) + " s");
    const double a_overlap = std::sqrt(r * r - 0.25 * spacing * spacing);
    if (air_load == AirLoadModel::cross_flow && dynamics.n_beads > 1 && g.neck_radius <= a_overlap)
      reject_parameter(file, "Air load/Cross flow/neck radius", text(g.neck_radius / r),
                       "above the overlap's contact radius " + text(a_overlap / r) +
                           " (in bead radii)");
    if (air_load == AirLoadModel::cross_flow) {
      // bead i is boundary id i of the mesh; the channel's ids start at cross_flow_inlet
      if (dynamics.n_beads >= int(cross_flow_inlet))
        reject_parameter(file, "Chain/number of beads", text(dynamics.n_beads),
                         "at most " + text(int(cross_flow_inlet) - 1) + " with the cross flow");
      // the mesher needs a gap of one bead cell between a bead and the channel's boundary
      const double least = (r + g.bead_size) / sigma; // in diameters
      for (const char* entry : {"inlet length", "outlet length", "half width"})
        if (!(prm.get_double(entry) > least))
          reject_parameter(
              file, std::string("Air load/Cross flow/") + entry, text(prm.get_double(entry)),
              "above " + text(least) + " diameters (a bead radius plus one bead cell size)");
      if (!(end_gap > g.bead_size))
        reject_parameter(file, "Air load/Cross flow/end gap", text(end_gap / sigma),
                         "above the bead cell size, " + text(g.bead_size / sigma) + " diameters");
    }
  }
  prm.leave_subsection();
  prm.leave_subsection();

  prm.enter_subsection("Friction");
  const std::string law = prm.get("law");
  dynamics.friction = law == "none"      ? FrictionModel::none
                      : law == "coulomb" ? FrictionModel::coulomb
                                         : FrictionModel::velocity_weakening;
  dynamics.velocity_weakening.mu_s = prm.get_double("static friction");
  dynamics.velocity_weakening.mu_d = prm.get_double("dynamic friction");
  dynamics.velocity_weakening.decay = prm.get_double("decay coefficient");
  dynamics.coulomb.mu = dynamics.velocity_weakening.mu_s;
  if (dynamics.velocity_weakening.mu_d > dynamics.velocity_weakening.mu_s)
    reject_parameter(file, "Friction/dynamic friction", text(dynamics.velocity_weakening.mu_d),
                     "at most the static friction " + text(dynamics.velocity_weakening.mu_s));
  dynamics.lock_rotation = prm.get("bead rotation") == "locked";
  dynamics.rolling_springs = prm.get("bead rotation") == "elastic patch";
  dynamics.rolling_stiffness_factor = prm.get_double("rolling stiffness factor");
  dynamics.rolling_limit_coefficient = prm.get_double("rolling limit coefficient");
  dynamics.rolling_friction = prm.get_double("rolling friction");
  prm.leave_subsection();

  prm.enter_subsection("Time");
  dynamics.dt = prm.get_double("time step");
  dynamics.end_time = prm.get_double("end time");
  dynamics.output_interval = prm.get_double("output interval");
  dynamics.after_breach = prm.get_double("after breach");
  accept_unsafe_dt = prm.get_bool("accept unsafe time step");
  prm.leave_subsection();

  prm.enter_subsection("Fine and coarse");
  contact_modulus =
      prm.get("contact modulus") == "hertz" ? ContactModulus::hertz : ContactModulus::galerkin;
  compare_with_hertz_chain = prm.get_bool("compare with hertz chain");
  prm.leave_subsection();

  prm.enter_subsection("Prestress");
  prestress = prm.get("model") == "3d" ? PrestressModel::three_d : PrestressModel::axisymmetric;
  prm.enter_subsection("3D");
  chain3d = Chain3dSettings{};
  chain3d.n_beads = unsigned(dynamics.n_beads);
  chain3d.radius = bead.radius;
  chain3d.youngs_modulus = bead.youngs_modulus;
  chain3d.poisson_ratio = bead.poisson_ratio;
  chain3d.overlap = dynamics.overlap;
  chain3d.friction =
      dynamics.friction == FrictionModel::none ? 0.0 : dynamics.velocity_weakening.mu_s;
  chain3d.air_pressure = dynamics.pressure_difference;
  chain3d.degree = unsigned(prm.get_integer("degree"));
  chain3d.friction_cone = prm.get("friction") == "isotropic cone";
  cross_flow_traction_3d = prm.get("cross-flow load") == "traction";
  chain3d.cells_per_contact_radius = prm.get_double("cells per contact radius");
  chain3d.zone_radius = prm.get_double("zone radius");
  chain3d.candidate_radius = prm.get_double("candidate radius");
  chain3d.supports =
      prm.get("end supports") == "walls" ? EndSupport3d::walls : EndSupport3d::clamped;
  chain3d.wall_friction = chain3d.friction;
  chain3d.density = dynamics.material.density;
  study_3d.clear();
  for (const std::string& item :
       dealii::Utilities::split_string_list(prm.get("study resolutions"))) {
    const auto parts = dealii::Utilities::split_string_list(item, ':');
    double deg = 0, cells = 0;
    bool ok = parts.size() == 2;
    try {
      if (ok) deg = std::stod(parts[0]), cells = std::stod(parts[1]);
    } catch (...) {
      ok = false;
    }
    if (!ok || (deg != 1 && deg != 2) || !(cells >= 1))
      reject_parameter(file, "Prestress/3D/study resolutions", item,
                       "a list of degree:cells per contact radius, degree 1 or 2, cells >= 1");
    study_3d.push_back({unsigned(deg), cells});
  }
  prm.enter_subsection("Lifetime");
  lifetime_3d = prm.get_bool("march");
  march_3d = Chain3dMarchSettings{};
  march_3d.time_step = prm.get_double("time step");
  march_3d.end_time = prm.get_double("end time");
  march_3d.output_interval = prm.get_double("output interval");
  march_3d.newmark_gamma = prm.get_double("newmark gamma");
  march_3d.geometric_stiffness = prm.get_bool("geometric stiffness");
  march_3d.contacts =
      prm.get("contacts") == "frozen" ? MarchContacts::frozen : MarchContacts::active_set;
  march_3d.max_contact_iterations = unsigned(prm.get_integer("contact iterations"));
  march_3d.checkpoint_every = unsigned(prm.get_integer("checkpoint interval"));
  march_3d.max_step_cuts = unsigned(prm.get_integer("step cuts"));
  // the frozen ties have no gaps to correct
  march_3d.kinematics = prm.get("contact kinematics") == "finite rotations" &&
                                march_3d.contacts == MarchContacts::active_set
                            ? ContactKinematics::finite_rotations
                            : ContactKinematics::linear;
  march_3d.after_breach = 0;
  march_3d.unstable_mode = prm.get_bool("unstable mode");
  march_3d.unstable_modes = unsigned(prm.get_integer("unstable modes"));
  compare_march_with_rigid_beads = prm.get_bool("compare with rigid beads");
  if (lifetime_3d) {
    if (!(march_3d.time_step > 0))
      reject_parameter(file, "Prestress/3D/Lifetime/time step", text(march_3d.time_step), "> 0");
    if (!(march_3d.end_time >= march_3d.time_step))
      reject_parameter(file, "Prestress/3D/Lifetime/end time", text(march_3d.end_time),
                       ">= Prestress/3D/Lifetime/time step");
    if (!(march_3d.output_interval > 0))
      reject_parameter(file, "Prestress/3D/Lifetime/output interval",
                       text(march_3d.output_interval), "> 0");
    if (march_3d.end_time / march_3d.time_step > 1e6)
      reject_parameter(file, "Prestress/3D/Lifetime/end time", text(march_3d.end_time),
                       "at most 1e6 time steps (each is an AMG-CG solve)");
    if (chain3d.supports != EndSupport3d::clamped)
      reject_parameter(file, "Prestress/3D/Lifetime/march", "true",
                       "only with Prestress/3D/end supports = clamped");
    if (prestress != PrestressModel::three_d)
      reject_parameter(file, "Prestress/3D/Lifetime/march", "true",
                       "only with Prestress/model = 3d");
    if (chain3d.n_beads < 3)
      reject_parameter(file, "Prestress/3D/Lifetime/march", "true",
                       "needs Chain/number of beads >= 3 (the clamped end beads and a free one)");
  }
  prm.leave_subsection();
  prm.leave_subsection();
  prm.leave_subsection();
  if (prestress == PrestressModel::three_d && mode == ChainMode::chain) {
    if (dynamics.n_beads < 2 || dynamics.n_beads > 64)
      reject_parameter(file, "Chain/number of beads", text(dynamics.n_beads),
                       "2 to 64 with Prestress/model = 3d");
    if (chain3d.friction == 0 && dynamics.n_beads > 2)
      reject_parameter(file, "Friction/law", "none",
                       "a friction law with Prestress/model = 3d and more than 2 beads (the inner "
                       "beads of a frictionless straight chain are a mechanism)");
    if (chain3d.friction == 0 && chain3d.air_pressure != 0)
      reject_parameter(
          file, "Friction/law", "none",
          "a friction law with Prestress/model = 3d and an air load (Air load/pressure "
          "difference = " +
              text(chain3d.air_pressure) +
              " Pa: frictionless contacts and walls cannot carry it), or Air "
              "load/pressure difference = 0");
    if (air_load == AirLoadModel::flow)
      reject_parameter(file, "Air load/model", "flow",
                       "prescribed or cross flow with Prestress/model = 3d (the axisymmetric "
                       "flow loads the chain along its axis, the 3D chain carries a load across "
                       "it)");
    if (cross_flow_traction_3d && air_load != AirLoadModel::cross_flow)
      reject_parameter(file, "Prestress/3D/cross-flow load", "traction",
                       "bead force unless Air load/model = cross flow (the traction is the "
                       "cross flow's)");
    if (air_load == AirLoadModel::cross_flow && cross_flow_load_in_time)
      reject_parameter(file, "Air load/Cross flow/load in time", "history",
                       "mean with Prestress/model = 3d (the 3D chain is static: it takes the "
                       "flow's per-bead forces, steady or time-averaged)");
  }

  prm.enter_subsection("Study");
  study_cells_per_radius = doubles(prm.get("cells per contact radius"));
  study_degrees.clear();
  for (const double d : doubles(prm.get("degrees"))) study_degrees.push_back(unsigned(d));
  sweep_pressures = doubles(prm.get("pressure differences"));
  sweep_overlaps = doubles(prm.get("overlaps"));
  for (const double o : sweep_overlaps)
    if (!(o > 0) || !(o < 0.01))
      reject_parameter(file, "Study/overlaps", text(o), "each in (0, 0.01) (overlap / sigma)");
  prm.leave_subsection();
}

} // namespace airgrain::chain
