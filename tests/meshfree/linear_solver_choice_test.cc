// The "linear solver" entry of airgrain-meshfree's parameter files
// (meshfree/linear_solver_choice.h): every name a section allows maps to its own LinearSolver, the
// large-cloud sections allow only the two that scale (LU, block FGMRES), and a name outside the
// pattern is an error, not a default; the same for the "steady Schur approximation" entry.
#include <set>
#include <stdexcept>
#include <string>

#include <deal.II/base/patterns.h>
#include <gtest/gtest.h>

#include "meshfree/linear_solver_choice.h"

using namespace airgrain::meshfree;

namespace {
std::set<std::string> names_of(const std::string& pattern) {
  std::set<std::string> names;
  std::size_t start = 0;
  for (std::size_t bar = pattern.find('|');; bar = pattern.find('|', start)) {
    names.insert(pattern.substr(start, bar - start));
    if (bar == std::string::npos) break;
    start = bar + 1;
  }
  return names;
}
} // namespace

TEST(LinearSolverChoice, EveryAllowedNameMapsToItsOwnSolver) {
  const auto names = names_of(linear_solver_names(true));
  ASSERT_EQ(names.size(), 4u);
  std::set<LinearSolver> solvers;
  for (const auto& name : names) {
    EXPECT_TRUE(dealii::Patterns::Selection(linear_solver_names(true)).match(name)) << name;
    solvers.insert(linear_solver_from_name(name));
  }
  EXPECT_EQ(solvers.size(), names.size()); // no two names mean the same solver
  EXPECT_EQ(linear_solver_from_name("direct"), LinearSolver::direct);
  EXPECT_EQ(linear_solver_from_name("trilinos block"), LinearSolver::trilinos_block);
}

TEST(LinearSolverChoice, LargeCloudSectionsOfferOnlyTheLuAndTheBlockSolver) {
  const dealii::Patterns::Selection large(linear_solver_names(false));
  EXPECT_TRUE(large.match("direct"));
  EXPECT_TRUE(large.match("trilinos block"));
  EXPECT_FALSE(large.match("trilinos ilu"));
  EXPECT_FALSE(large.match("trilinos amg"));
}

TEST(LinearSolverChoice, AnUnknownNameIsAnErrorNamingTheAllowedOnes) {
  try {
    linear_solver_from_name("umfpack");
    FAIL() << "no error for an unknown solver name";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("umfpack"), std::string::npos) << what;
    EXPECT_NE(what.find("trilinos block"), std::string::npos) << what;
  }
}

TEST(SteadySchurChoice, EveryAllowedNameMapsToItsOwnApproximationAndOthersAreErrors) {
  const auto names = names_of(steady_schur_names());
  ASSERT_EQ(names.size(), 2u);
  std::set<SchurApproximation> approximations;
  for (const auto& name : names) approximations.insert(steady_schur_from_name(name));
  EXPECT_EQ(approximations.size(), names.size());
  EXPECT_EQ(steady_schur_from_name("least squares commutator"),
            SchurApproximation::least_squares_commutator);
  EXPECT_EQ(steady_schur_from_name("viscous"), SchurApproximation::viscous);
  // SIMPLE alone is the time steps' choice, not offered for steady systems (no convergence on
  // the sphere array at 12 nodes per diameter, docs/meshfree.md §5)
  EXPECT_THROW(steady_schur_from_name("simple"), std::invalid_argument);
}
