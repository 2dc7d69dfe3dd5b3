#pragma once
// Parameters of the mesh-free chain scene (issue #7, item 5; paper Sec. III, Fig. 5): a bed of
// grains whose contact network is one chain, air driven through it by a pressure difference
// (paper: 65 Pa), run to an end time or a budget of air steps / wall time. A case file is a
// scene when it has `subsection Assembly`; see cases/meshfree_chain_scene*.prm.
#include <string>

#include <deal.II/base/parameter_handler.h>

#include "meshfree/assembly.h"
#include "meshfree/assembly_bed.h"
#include "meshfree/vibrated_bed.h"

namespace airgrain::meshfree {

struct SceneParameters {
  PlaneBedSettings bed;
  BedVibration vibration;      // gamma 0: the settled bed is the assembly
  double youngs_modulus = 5e7; // Pa (soft grains: the DEM step follows it)
  double headroom = 6;         // diameters of air above the settled bed
  AssemblySettings assembly;
  double nodes_per_diameter = 6;
  double end_time = 0.01;           // s of air-grain time after settling
  long long max_air_steps = 0;      // 0: no limit
  double wall_budget = 0;           // s; 0: no limit
  int snapshot_interval = 10;       // air steps
  int checkpoint_interval = 10;     // air steps; 0: no checkpoints
  double touch_tolerance = 0.02;    // chains: gap below this fraction of the mean diameter bonds
  std::size_t schulz_max_size = 20; // Schulz fit of the chains of 2 ... this many grains
};

void declare_scene_parameters(dealii::ParameterHandler& prm);
// Reads and checks them; InputError (file, entry, value, allowed) on inconsistent values.
SceneParameters read_scene_parameters(dealii::ParameterHandler& prm, const std::string& file);

} // namespace airgrain::meshfree
