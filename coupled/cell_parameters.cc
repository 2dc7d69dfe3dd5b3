#include "coupled/cell_parameters.h"

#include "core/constants.h"
#include "core/input_error.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

namespace airgrain {

using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

std::vector<std::string> known_cell_effects() {
  return {"gravity", "vibration", "grain contacts", "walls", "friction", "rolling resistance",
          "air"};
}

bool CellParameters::has_effect(const std::string& e) const {
  return std::find(effects.begin(), effects.end(), e) != effects.end();
}

void CellParameters::declare(ParameterHandler& prm) {
  prm.enter_subsection("Cell");
  prm.declare_entry("geometry", "slab", Patterns::Selection("annulus|sector|slab"),
                    "annulus: the full annular cell of the paper; sector: an annular sector with "
                    "periodic angular boundaries; slab: the unrolled gap, periodic along the "
                    "circumference (x), walls across the gap (y).");
  prm.declare_entry("inner radius", "0.03", Patterns::Double(1e-4),
                    "R0, radius of the inner cylinder [m]");
  prm.declare_entry("gap", "0.0021", Patterns::Double(1e-5),
                    "t, radial gap between the cylinders [m]");
  prm.declare_entry("inner height", "0.12", Patterns::Double(1e-4),
                    "Height of the inner cylinder [m]");
  prm.declare_entry("outer height", "0.085", Patterns::Double(1e-4),
                    "Height of the outer cylinder, open to the atmosphere at its top [m]");
  prm.declare_entry("sector angle", "10", Patterns::Double(0.01, 180),
                    "Angle of the periodic sector [degrees] (geometry = sector)");
  prm.declare_entry("slab length", "0.01", Patterns::Double(1e-4),
                    "Periodic length along the circumference [m] (geometry = slab)");
  prm.declare_entry("fill height", "0.042", Patterns::Double(1e-5),
                    "H0, height the beads fill to at the mean solid fraction [m]");
  prm.declare_entry("solid fraction", "0.55", Patterns::Double(0.01, 0.74),
                    "Mean solid fraction of the fill (FCC lattice insertion, then settling)");
  prm.leave_subsection();

  prm.enter_subsection("Grains");
  prm.declare_entry("diameter", "330e-6", Patterns::Double(1e-7), "Mean bead diameter sigma [m]");
  prm.declare_entry("size distribution", "monodisperse",
                    Patterns::Selection("monodisperse|uniform|gaussian"),
                    "Bead sizes: one diameter; uniform in diameter +- spread; gaussian with "
                    "standard deviation spread, truncated at 2 standard deviations");
  prm.declare_entry("size spread", "55e-6", Patterns::Double(0), "Size spread [m] (paper: 55e-6)");
  prm.declare_entry("density", "2500", Patterns::Double(1),
                    "Bead density [kg/m^3] (Table I, corrected)");
  prm.declare_entry("youngs modulus", "63e9", Patterns::Double(1e3), "Young's modulus E [Pa]");
  prm.declare_entry("poisson ratio", "0.22", Patterns::Double(0, 0.5), "Poisson ratio nu");
  prm.declare_entry("restitution", "0.9", Patterns::Double(1e-4, 1.0),
                    "Normal coefficient of restitution e (grain-grain and grain-wall)");
  prm.declare_entry("seed", "1", Patterns::Integer(0), "Random seed of the fill");
  prm.declare_entry("import dump", "", Patterns::Anything(),
                    "LIGGGHTS/LAMMPS text dump to take the grains from instead of filling "
                    "(columns id x y z radius, optional vx vy vz omegax omegay omegaz)");
  prm.leave_subsection();

  prm.enter_subsection("Walls");
  prm.declare_entry("material", "plexiglas", Patterns::Selection("plexiglas|glass|custom"),
                    "Wall material: Plexiglas (E = 3.2 GPa, nu = 0.35) as the paper's cell, glass "
                    "as the beads, or custom");
  prm.declare_entry("youngs modulus", "3.2e9", Patterns::Double(1e3), "Custom wall E [Pa]");
  prm.declare_entry("poisson ratio", "0.35", Patterns::Double(0, 0.5), "Custom wall nu");
  prm.leave_subsection();

  prm.enter_subsection("Vibration");
  prm.declare_entry("amplitude", "0.0017", Patterns::Double(0),
                    "A in z = A sin(w t) [m] (paper: 0.17 cm)");
  prm.declare_entry("frequency", "30.8", Patterns::Double(0), "w / 2 pi [Hz]");
  prm.declare_entry("Gamma", "0", Patterns::Double(0),
                    "Peak acceleration A w^2 / g; when > 0 it sets the frequency");
  prm.declare_entry("method", "cell frame", Patterns::Selection("cell frame|moving walls"),
                    "cell frame: grains feel g_eff = g + A w^2 sin(w t) e_z, walls at rest; "
                    "moving walls: the lab frame, all walls move as z = A sin(w t)");
  prm.declare_entry("motion expression", "", Patterns::Anything(),
                    "Optional displacement z(t) of the cell in muparser syntax (e.g. "
                    "'0.0017*sin(2*pi*30.8*t)'); replaces A sin(w t)");
  prm.leave_subsection();

  prm.enter_subsection("Contacts");
  prm.declare_entry("normal model", "hertz", Patterns::Selection("hertz|linear"),
                    "hertz: LIGGGHTS 'model hertz' formulas; linear: spring-dashpot");
  prm.declare_entry("friction law", "velocity weakening",
                    Patterns::Selection("coulomb|velocity weakening|rate and state"),
                    "coulomb: constant mu; velocity weakening: Eq. (1) mu_c = mu_d + (mu_s - "
                    "mu_d) exp(-C V_rel); rate and state: Dieterich aging law");
  prm.declare_entry("static friction", "0.6", Patterns::Double(0), "mu_s of Eq. (1)");
  prm.declare_entry("dynamic friction", "0.47", Patterns::Double(0),
                    "mu_d of Eq. (1) (= tan theta_d)");
  prm.declare_entry("decay coefficient", "10", Patterns::Double(0), "C of Eq. (1) [s/m]");
  prm.declare_entry("coulomb friction", "0.5", Patterns::Double(0), "mu of the constant law");
  prm.declare_entry("rate state mu0", "0.47", Patterns::Double(0), "mu_0 at V_0 in steady state");
  prm.declare_entry("rate state a", "0.01", Patterns::Double(0), "Direct effect a");
  prm.declare_entry("rate state b", "0.015", Patterns::Double(0), "Evolution effect b");
  prm.declare_entry("rate state Dc", "1e-6", Patterns::Double(1e-15),
                    "Critical slip distance D_c [m]");
  prm.declare_entry("rate state V0", "1e-3", Patterns::Double(1e-15), "Reference speed V_0 [m/s]");
  prm.declare_entry("rolling friction", "0.0", Patterns::Double(0),
                    "mu_r of the constant-torque rolling resistance (effect 'rolling resistance')");
  prm.declare_entry("linear stiffness", "1e4", Patterns::Double(1e-6),
                    "k_n of the linear model [N/m]");
  prm.declare_entry("restitution mapping", "exact", Patterns::Selection("exact|liggghts"),
                    "exact: damping calibrated so collisions rebound at e; liggghts: Tsuji's "
                    "formula as LIGGGHTS (for side-by-side runs)");
  prm.declare_entry(
      "tangential cap", "total", Patterns::Selection("total|liggghts"),
      "total: the Coulomb limit caps spring + dashpot (physical Coulomb); liggghts: "
      "it caps the spring alone and the dashpot is added while sticking (LIGGGHTS 3.x "
      "'tangential history', for side-by-side runs)");
  prm.declare_entry("tangential damping", "true", Patterns::Bool(),
                    "Viscous damping of the tangential spring while sticking (LIGGGHTS default)");
  prm.leave_subsection();

  prm.enter_subsection("Time");
  prm.declare_entry(
      "time step", "2e-8", Patterns::Double(1e-15),
      "DEM time step dt [s] (default safe for 330 um glass beads: 0.2 t_R = 3.5e-8 s)");
  prm.declare_entry("end time", "0.1", Patterns::Double(0), "Simulated time after settling [s]");
  prm.declare_entry("settle time", "0.02", Patterns::Double(0),
                    "Settling of the fill under gravity before the vibration starts [s]");
  prm.declare_entry("accept unsafe time step", "false", Patterns::Bool(),
                    "Run even when dt exceeds the Rayleigh/Hertz limits");
  prm.declare_entry("impact speed", "0", Patterns::Double(0),
                    "Impact speed for the Hertz contact time [m/s]; 0: A w + sqrt(2 g sigma)");
  prm.declare_entry("threads", "0", Patterns::Integer(0, 1024),
                    "Threads for the DEM loops (pairs, walls, integration); 0: all cores "
                    "(OMP_NUM_THREADS if set). Results differ from one thread only at round-off.");
  prm.declare_entry("neighbour skin", "0", Patterns::Double(0),
                    "Verlet skin of the neighbour list [m]; 0: 0.3 times the smallest diameter");
  prm.declare_entry("spatial sort", "true", Patterns::Bool(),
                    "Re-sort grains along space at every neighbour rebuild (faster; off keeps "
                    "the fill order)");
  prm.leave_subsection();

  prm.enter_subsection("Output");
  prm.declare_entry("snapshot interval", "0.01", Patterns::Double(0),
                    "HDF5 snapshots every ... s (0: off)");
  prm.declare_entry("series interval", "1e-4", Patterns::Double(0), "series.csv rows every ... s");
  prm.declare_entry("view interval", "0.02", Patterns::Double(0),
                    "Front-view PNG pictures every ... s (0: off)");
  prm.declare_entry("checkpoint interval", "0.05", Patterns::Double(0),
                    "Checkpoints every ... s (0: only at the end)");
  prm.declare_entry("view width", "1000", Patterns::Integer(64, 8192),
                    "Width of the PNG views [pixels]");
  prm.declare_entry("void pixels per diameter", "6", Patterns::Double(0, 64),
                    "Resolution of the front view rendered at every series.csv row to measure "
                    "the voids of the bed (paper Sec. IV A 2: void area S and S* = S/(H0 C)) "
                    "[pixels per grain diameter, at least 4]; 0: no void columns");
  prm.leave_subsection();

  prm.enter_subsection("Watchdog");
  prm.declare_entry("max speed", "20", Patterns::Double(0), "Largest allowed grain speed [m/s]");
  prm.declare_entry("max overlap", "0.1", Patterns::Double(0),
                    "Largest allowed overlap as a fraction of the smaller diameter");
  prm.declare_entry("check interval", "100", Patterns::Integer(1), "Steps between checks");
  prm.leave_subsection();

  AirParameters::declare(prm);

  prm.enter_subsection("Effects");
  prm.declare_entry("enabled", "gravity, vibration, grain contacts, walls, friction",
                    Patterns::List(Patterns::Selection("gravity|vibration|grain contacts|walls|"
                                                       "friction|rolling resistance|air"),
                                   0, 16),
                    "The effects this scene simulates; nothing else is built or costs time");
  prm.leave_subsection();
}

void CellParameters::parse(ParameterHandler& prm) {
  const std::string& f = source_file;
  prm.enter_subsection("Cell");
  const std::string g = prm.get("geometry");
  geometry = g == "annulus" ? CellGeometry::annulus
                            : (g == "sector" ? CellGeometry::sector : CellGeometry::slab);
  inner_radius = prm.get_double("inner radius");
  gap = prm.get_double("gap");
  inner_height = prm.get_double("inner height");
  outer_height = prm.get_double("outer height");
  sector_angle_deg = prm.get_double("sector angle");
  slab_length = prm.get_double("slab length");
  fill_height = prm.get_double("fill height");
  solid_fraction = prm.get_double("solid fraction");
  prm.leave_subsection();

  prm.enter_subsection("Grains");
  sizes.diameter = prm.get_double("diameter");
  const std::string sd = prm.get("size distribution");
  sizes.kind = sd == "uniform" ? SizeDistribution::uniform
                               : (sd == "gaussian" ? SizeDistribution::gaussian
                                                   : SizeDistribution::monodisperse);
  sizes.spread = prm.get_double("size spread");
  grain_material.density = prm.get_double("density");
  grain_material.youngs_modulus = prm.get_double("youngs modulus");
  grain_material.poisson_ratio = prm.get_double("poisson ratio");
  grain_material.restitution = prm.get_double("restitution");
  seed = std::uint64_t(prm.get_integer("seed"));
  import_dump = prm.get("import dump");
  prm.leave_subsection();

  prm.enter_subsection("Walls");
  const std::string wm = prm.get("material");
  if (wm == "glass")
    wall_material = grain_material;
  else if (wm == "plexiglas")
    wall_material = Material::plexiglas();
  else {
    wall_material = Material::plexiglas();
    wall_material.youngs_modulus = prm.get_double("youngs modulus");
    wall_material.poisson_ratio = prm.get_double("poisson ratio");
  }
  wall_material.restitution = grain_material.restitution;
  prm.leave_subsection();

  prm.enter_subsection("Vibration");
  amplitude = prm.get_double("amplitude");
  frequency = prm.get_double("frequency");
  gamma = prm.get_double("Gamma");
  vibration_method = prm.get("method") == "moving walls" ? VibrationMethod::moving_walls
                                                         : VibrationMethod::cell_frame;
  motion_expression = prm.get("motion expression");
  prm.leave_subsection();

  prm.enter_subsection("Contacts");
  normal_model = prm.get("normal model") == "linear" ? NormalModel::linear : NormalModel::hertz;
  const std::string fl = prm.get("friction law");
  friction_model = fl == "coulomb" ? FrictionModel::coulomb
                                   : (fl == "rate and state" ? FrictionModel::rate_and_state
                                                             : FrictionModel::velocity_weakening);
  mu_s = prm.get_double("static friction");
  mu_d = prm.get_double("dynamic friction");
  decay = prm.get_double("decay coefficient");
  mu_coulomb = prm.get_double("coulomb friction");
  rate_state.mu0 = prm.get_double("rate state mu0");
  rate_state.a = prm.get_double("rate state a");
  rate_state.b = prm.get_double("rate state b");
  rate_state.dc = prm.get_double("rate state Dc");
  rate_state.v0 = prm.get_double("rate state V0");
  rolling_friction = prm.get_double("rolling friction");
  linear_stiffness = prm.get_double("linear stiffness");
  restitution_mapping = prm.get("restitution mapping") == "liggghts" ? RestitutionMapping::liggghts
                                                                     : RestitutionMapping::exact;
  tangential_damping = prm.get_bool("tangential damping");
  tangential_cap =
      prm.get("tangential cap") == "liggghts" ? TangentialCap::liggghts : TangentialCap::total;
  prm.leave_subsection();

  prm.enter_subsection("Time");
  dt = prm.get_double("time step");
  end_time = prm.get_double("end time");
  settle_time = prm.get_double("settle time");
  accept_unsafe_dt = prm.get_bool("accept unsafe time step");
  impact_speed = prm.get_double("impact speed");
  threads = prm.get_integer("threads");
  neighbour_skin = prm.get_double("neighbour skin");
  spatial_sort = prm.get_bool("spatial sort");
  prm.leave_subsection();

  prm.enter_subsection("Output");
  snapshot_interval = prm.get_double("snapshot interval");
  series_interval = prm.get_double("series interval");
  view_interval = prm.get_double("view interval");
  checkpoint_interval = prm.get_double("checkpoint interval");
  view_width = prm.get_integer("view width");
  void_pixels_per_diameter = prm.get_double("void pixels per diameter");
  prm.leave_subsection();

  prm.enter_subsection("Watchdog");
  max_speed = prm.get_double("max speed");
  max_overlap = prm.get_double("max overlap");
  check_interval = prm.get_integer("check interval");
  prm.leave_subsection();

  prm.enter_subsection("Effects");
  effects = dealii::Utilities::split_string_list(prm.get("enabled"));
  prm.leave_subsection();

  // ---- consistency (DESIGN.md §5): stop before the run with file, entry, value, allowed ----
  auto num = [](double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%g", v);
    return std::string(b);
  };
  if (void_pixels_per_diameter > 0 && void_pixels_per_diameter < 4)
    throw InputError(origin("Output/void pixels per diameter"), "Output/void pixels per diameter",
                     num(void_pixels_per_diameter),
                     "0 (off) or at least 4 pixels per diameter (the image pipeline needs them)");
  if (fill_height > outer_height)
    throw InputError(origin("Cell/fill height"), "Cell/fill height", num(fill_height),
                     "at most the outer cylinder height (Cell/outer height = " + num(outer_height) +
                         " m)");
  if (outer_height > inner_height)
    throw InputError(origin("Cell/outer height"), "Cell/outer height", num(outer_height),
                     "at most Cell/inner height = " + num(inner_height) + " m");
  if (sizes.max_diameter() >= gap)
    throw InputError(origin("Grains/diameter"), "Grains/diameter", num(sizes.diameter),
                     "largest bead (" + num(sizes.max_diameter()) +
                         " m) below Cell/gap = " + num(gap) + " m");
  if (sizes.kind != SizeDistribution::monodisperse &&
      sizes.spread >= (sizes.kind == SizeDistribution::gaussian ? 0.5 : 1.0) * sizes.diameter)
    throw InputError(origin("Grains/size spread"), "Grains/size spread", num(sizes.spread),
                     "below the diameter (uniform) or half of it (gaussian)");
  if (has_effect("air")) {
    air.parse(prm, f);
    air.grid(*this, f); // checks the grid
  }
  if (has_effect("rolling resistance") && rolling_friction <= 0)
    throw InputError(origin("Contacts/rolling friction"), "Contacts/rolling friction",
                     num(rolling_friction), "> 0 when the effect 'rolling resistance' is enabled");
  if (has_effect("vibration") && amplitude > 0 && frequency <= 0 && gamma <= 0 &&
      motion_expression.empty())
    throw InputError(origin("Vibration/frequency"), "Vibration/frequency", num(frequency),
                     "> 0 (or Vibration/Gamma > 0) when the effect 'vibration' is enabled");
  if (friction_model == FrictionModel::velocity_weakening && mu_d > mu_s)
    throw InputError(origin("Contacts/dynamic friction"), "Contacts/dynamic friction", num(mu_d),
                     "at most Contacts/static friction = " + num(mu_s));
  if (geometry == CellGeometry::slab && slab_length < 6 * sizes.max_diameter())
    throw InputError(origin("Cell/slab length"), "Cell/slab length", num(slab_length),
                     "at least 6 bead diameters (" + num(6 * sizes.max_diameter()) + " m)");
  if (geometry == CellGeometry::sector &&
      inner_radius * sector_angle_deg * M_PI / 180.0 < 6 * sizes.max_diameter())
    throw InputError(origin("Cell/sector angle"), "Cell/sector angle", num(sector_angle_deg),
                     "an arc at the inner radius of at least 6 bead diameters (>= " +
                         num(6 * sizes.max_diameter() / inner_radius * 180.0 / M_PI) + " degrees)");
  if (!import_dump.empty() && !std::ifstream(import_dump))
    throw InputError(origin("Grains/import dump"), "Grains/import dump", import_dump,
                     "an existing dump file");
}

double CellParameters::angular_frequency() const {
  if (gamma > 0 && amplitude > 0) return std::sqrt(gamma * constants::standard_gravity / amplitude);
  return 2 * M_PI * frequency;
}

double CellParameters::gamma_value() const {
  const double w = angular_frequency();
  return amplitude * w * w / constants::standard_gravity;
}

DemSettings CellParameters::dem_settings() const {
  DemSettings s;
  s.dt = dt;
  s.gravity = {0, 0, -constants::standard_gravity};
  s.gravity_on = has_effect("gravity");
  s.normal_model = normal_model;
  s.friction_model = has_effect("friction") ? friction_model : FrictionModel::none;
  s.grain_material = grain_material;
  s.wall_material = wall_material;
  s.linear_kn = linear_stiffness;
  s.linear_kn_wall = linear_stiffness;
  s.coulomb.mu = mu_coulomb;
  s.velocity_weakening = {mu_s, mu_d, decay};
  s.rate_state = rate_state;
  s.new_contact_theta = rate_state.dc / rate_state.v0;
  s.rolling_resistance = has_effect("rolling resistance");
  s.rolling_friction = rolling_friction;
  s.restitution_mapping = restitution_mapping;
  s.tangential_damping = tangential_damping;
  s.tangential_cap = tangential_cap;
  s.threads = threads;
  s.skin = neighbour_skin;
  s.spatial_sort = spatial_sort;
  return s;
}

std::string CellParameters::origin(const std::string& entry) const {
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq != std::string::npos && o.substr(0, eq) == entry) return "--set " + o;
  }
  return source_file;
}

} // namespace airgrain
