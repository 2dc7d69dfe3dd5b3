#pragma once
// Parameters of an airgrain-cell scene (DESIGN.md §3.1-3.3, §4), declared with their defaults,
// allowed ranges and documentation in the deal.II ParameterHandler style (step-by-step tutorials).
#include <string>
#include <vector>

#include "coupled/air_parameters.h"
#include "granular/dem_system.h"
#include "granular/fill.h"

namespace dealii {
class ParameterHandler;
}

namespace airgrain {

enum class CellGeometry { annulus, sector, slab };
enum class VibrationMethod { cell_frame, moving_walls };

struct CellParameters {
  // Cell (paper Sec. II, IV A)
  CellGeometry geometry = CellGeometry::slab;
  double inner_radius = 0.03;
  double gap = 0.0021;
  double inner_height = 0.12;
  double outer_height = 0.085;
  double sector_angle_deg = 10.0;
  double slab_length = 0.01;
  double fill_height = 0.042;
  double solid_fraction = 0.55;
  // Grains
  GrainSizes sizes;
  Material grain_material = Material::glass_beads();
  std::uint64_t seed = 1;
  std::string import_dump;
  // Walls
  Material wall_material = Material::plexiglas();
  // Vibration
  double amplitude = 0.0017;
  double frequency = 30.8;
  double gamma = 0.0; // > 0: sets the frequency from Gamma = A w^2 / g
  VibrationMethod vibration_method = VibrationMethod::cell_frame;
  std::string motion_expression;
  // Contacts
  NormalModel normal_model = NormalModel::hertz;
  FrictionModel friction_model = FrictionModel::velocity_weakening;
  double mu_s = 0.6, mu_d = 0.47, decay = 10.0, mu_coulomb = 0.5;
  RateStateFriction rate_state{};
  bool rolling_resistance = false;
  double rolling_friction = 0.0;
  double linear_stiffness = 1e4;
  RestitutionMapping restitution_mapping = RestitutionMapping::exact;
  bool tangential_damping = true;
  TangentialCap tangential_cap = TangentialCap::total;
  // Time
  double dt = 2e-8;
  double end_time = 0.1;
  double settle_time = 0.02;
  bool accept_unsafe_dt = false;
  double impact_speed = 0.0; // 0: from the vibration, A w + sqrt(2 g d)
  int threads = 0;           // DEM threads; 0: all cores
  double neighbour_skin = 0; // m; 0: 0.3 d_min
  bool spatial_sort = true;
  // Output
  double snapshot_interval = 0.01;
  double series_interval = 1e-4;
  double view_interval = 0.02;
  double checkpoint_interval = 0.05;
  int view_width = 1000;
  double void_pixels_per_diameter = 6; // 0: no void columns in series.csv
  // Watchdog
  double max_speed = 20.0;
  double max_overlap = 0.1;
  int check_interval = 100;
  // Effects (DESIGN.md §4)
  std::vector<std::string> effects{"gravity", "vibration", "grain contacts", "walls", "friction"};
  bool has_effect(const std::string& e) const;
  // Air (used when effects name "air")
  AirParameters air;

  std::string source_file;            // for error messages
  std::vector<std::string> overrides; // the command line's --set section/entry=value
  // Where an entry's value came from, for error messages: "--set entry=value" or the case file.
  std::string origin(const std::string& entry) const;

  static void declare(dealii::ParameterHandler& prm);
  // Reads the entries and checks their consistency; throws InputError naming source_file.
  void parse(dealii::ParameterHandler& prm);

  double angular_frequency() const;
  double gamma_value() const; // A w^2 / g
  DemSettings dem_settings() const;
};

std::vector<std::string> known_cell_effects();

} // namespace airgrain
