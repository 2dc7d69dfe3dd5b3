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

std::string steady_schur_names() {
  return "least squares commutator|viscous";
}

SchurApproximation steady_schur_from_name(const std::string& name) {
  if (name == "least squares commutator") return SchurApproximation::least_squares_commutator;
  if (name == "viscous") return SchurApproximation::viscous;
  throw std::invalid_argument("unknown steady Schur approximation '" + name +
                              "' (allowed: " + steady_schur_names() + ")");
}

std::string steady_schur_help() {
  return "pressure Schur complement of the block solver ('linear solver = trilinos block') on "
         "these steady systems: the least-squares commutator L^-1 M L^-1 with L factorized "
         "(17/36/42 FGMRES iterations at 8/12/16 nodes per diameter on the sphere array; the "
         "LU of L, one pressure per node, bounds the size), or SIMPLE plus I/mu with one AMG "
         "V-cycle (39/94/923 iterations; no LU, no size bound); docs/meshfree.md §5";
}

} // namespace airgrain::meshfree
