#pragma once
// The "linear solver" and "steady Schur approximation" entries of airgrain-meshfree's parameter
// files: one spelling of each LinearSolver (meshfree/vms_flow.h) and of each steady
// SchurApproximation (meshfree/block_preconditioner.h) for every section that offers them.
#include <string>

#include "meshfree/vms_flow.h"

namespace airgrain::meshfree {

// Pattern of the sections that solve large clouds (the chain scene, the fine-against-coarse
// packing): "direct|trilinos block"; with whole_system_preconditioners also the two
// preconditioners of the monolithic system: "direct|trilinos ilu|trilinos amg|trilinos block".
std::string linear_solver_names(bool whole_system_preconditioners);

// The LinearSolver a name of linear_solver_names(true) means (the pattern has checked the name;
// anything else throws std::invalid_argument).
LinearSolver linear_solver_from_name(const std::string& name);

// The "steady Schur approximation" entry (the block solver on steady systems,
// FlowSettings::steady_schur): "least squares commutator|viscous", and the approximation a name
// means (anything else throws std::invalid_argument).
std::string steady_schur_names();
SchurApproximation steady_schur_from_name(const std::string& name);
// the help text of that entry, shared by every section that offers it
std::string steady_schur_help();

} // namespace airgrain::meshfree
