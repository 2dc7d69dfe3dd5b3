#pragma once
// The "linear solver" entry of airgrain-meshfree's parameter files: one spelling of each
// LinearSolver (meshfree/vms_flow.h) for every section that offers a choice of them.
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

} // namespace airgrain::meshfree
