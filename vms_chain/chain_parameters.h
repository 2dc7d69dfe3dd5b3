#pragma once
// The parameters of an airgrain-chain scene (DESIGN.md §3.6), declared with their documentation.
#include <string>
#include <vector>

#include "vms_chain/axisymmetric_flow.h"
#include "vms_chain/bead_contact.h"
#include "vms_chain/chain_3d.h"
#include "vms_chain/chain_dynamics.h"
#include "vms_chain/cross_flow.h"

namespace dealii {
class ParameterHandler;
}

namespace airgrain::chain {

enum class ChainMode { chain, accuracy_study, lifetime_sweep };
enum class ContactModulus { galerkin, hertz };
enum class AirLoadModel { prescribed, flow, cross_flow };
enum class PrestressModel { axisymmetric, three_d };

// One resolution of the 3D accuracy study.
struct Resolution3d {
  unsigned degree;
  double cells_per_contact_radius;
};

struct ChainParameters {
  std::string source_file;
  ChainMode mode = ChainMode::chain;
  PrestressModel prestress = PrestressModel::axisymmetric;
  BeadContactSettings bead; // the Galerkin prestress (axisymmetric)
  Chain3dSettings chain3d;  // the Galerkin prestress (3d)
  std::vector<Resolution3d> study_3d;
  ChainDynamicsSettings dynamics; // the breakage stage
  AirLoadModel air_load = AirLoadModel::prescribed;
  AxisymmetricFlowSettings flow; // the air flow along the chain (air_load = flow)
  CrossFlowSettings cross_flow;
  // time-dependent cross flow: the breakage stage sees the air force as it builds up (the
  // per-step history) instead of its mean over the averaging window
  bool cross_flow_load_in_time = false; // the 3D air flow across the chain (air_load = cross_flow)
  // Prestress/model = 3d with the cross flow: the flow's traction over each whole bead (true) or
  // the uniform pressure on its lower half with the flow's net force (Prestress/3D/cross-flow load)
  bool cross_flow_traction_3d = false;
  // Prestress/3D/Lifetime: the 3D chain's own lifetime (vms_chain/chain_3d_dynamics.h)
  bool lifetime_3d = false;
  Chain3dMarchSettings march_3d;
  bool compare_march_with_rigid_beads = true;
  ContactModulus contact_modulus = ContactModulus::galerkin;
  bool compare_with_hertz_chain = true;
  bool accept_unsafe_dt = false;
  std::vector<double> study_cells_per_radius; // accuracy study
  std::vector<unsigned> study_degrees;
  std::vector<double> sweep_pressures; // lifetime sweep [Pa]
  std::vector<double> sweep_overlaps;  // lifetime sweep, overlap / sigma

  static void declare(dealii::ParameterHandler& prm);
  // Throws InputError naming the file and entry for inconsistent settings.
  void parse(dealii::ParameterHandler& prm, const std::string& file);
};

} // namespace airgrain::chain
