#include "meshfree/linear_solver_choice.h"

#include <stdexcept>

namespace airgrain::meshfree {

std::string linear_solver_names(bool whole_system_preconditioners) {
  return whole_system_preconditioners ? "direct|trilinos ilu|trilinos amg|trilinos block"
                                      : "direct|trilinos block";
}

LinearSolver linear_solver_from_name(const std::string& name) {
  if (name == "direct") return LinearSolver::direct;
  if (name == "trilinos ilu") return LinearSolver::trilinos_ilu;
  if (name == "trilinos amg") return LinearSolver::trilinos_amg;
  if (name == "trilinos block") return LinearSolver::trilinos_block;
  throw std::invalid_argument("unknown linear solver '" + name +
                              "' (allowed: " + linear_solver_names(true) + ")");
}

} // namespace airgrain::meshfree
