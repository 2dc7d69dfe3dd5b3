#pragma once
// The linear solve of the chain's elasticity models (bead_contact.cc, chain_3d.cc): conjugate
// gradients preconditioned with Trilinos ML algebraic multigrid, a fresh hierarchy per matrix
// (reusing the first one of an active-set loop doubled the CG iterations and saved no time),
// elliptic aggregation with the constant modes of the displacement components. x = 0 for b = 0.
#include <algorithm>
#include <vector>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/component_mask.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

namespace airgrain::chain {

// The ML AMG settings of both solves: elliptic aggregation with the given constant modes.
inline dealii::TrilinosWrappers::PreconditionAMG::AdditionalData
elastic_amg_data(bool higher_order_elements, const std::vector<std::vector<bool>>& modes) {
  dealii::TrilinosWrappers::PreconditionAMG::AdditionalData data;
  data.elliptic = true;
  data.higher_order_elements = higher_order_elements;
  data.smoother_sweeps = 2;
  data.aggregation_threshold = 0.02;
  data.constant_modes = modes;
  return data;
}

// Returns the CG iterations; relative tolerance `tolerance` on |b|.
template <int dim>
unsigned solve_elastic_cg_amg(const dealii::TrilinosWrappers::SparseMatrix& k,
                              dealii::Vector<double>& x, const dealii::Vector<double>& b,
                              const dealii::DoFHandler<dim>& dof, bool higher_order_elements,
                              double tolerance) {
  using namespace dealii;
  const double bn = b.l2_norm();
  x = 0;
  if (!(bn > 0)) return 0;
  TrilinosWrappers::PreconditionAMG amg;
  std::vector<std::vector<bool>> modes;
  DoFTools::extract_constant_modes(dof, ComponentMask(), modes);
  amg.initialize(k, elastic_amg_data(higher_order_elements, modes));
  SolverControl control(20000, std::max(1e-300, tolerance * bn));
  SolverCG<Vector<double>> cg(control);
  cg.solve(k, x, b, amg);
  return control.last_step();
}

// The constant modes of the whole DoFHandler (DoFTools::extract_constant_modes) restricted to the
// rows in `owned`, as the AMG of a row-distributed matrix takes them.
inline std::vector<std::vector<bool>>
restrict_constant_modes(const std::vector<std::vector<bool>>& all, const dealii::IndexSet& owned) {
  std::vector<std::vector<bool>> modes(all.size(), std::vector<bool>(owned.n_elements()));
  for (std::size_t c = 0; c < all.size(); ++c)
    for (std::size_t j = 0; j < owned.n_elements(); ++j)
      modes[c][j] = all[c][owned.nth_index_in_set(j)];
  return modes;
}

// The same for a row-distributed k (MPI, chain_3d.cc): x and b hold the rows in `owned`; the
// constant modes of the whole DoFHandler, restricted to them.
template <int dim>
unsigned solve_elastic_cg_amg_distributed(const dealii::TrilinosWrappers::SparseMatrix& k,
                                          dealii::TrilinosWrappers::MPI::Vector& x,
                                          const dealii::TrilinosWrappers::MPI::Vector& b,
                                          const dealii::DoFHandler<dim>& dof,
                                          const dealii::IndexSet& owned, bool higher_order_elements,
                                          double tolerance) {
  using namespace dealii;
  const double bn = b.l2_norm();
  x = 0;
  if (!(bn > 0)) return 0;
  std::vector<std::vector<bool>> all;
  DoFTools::extract_constant_modes(dof, ComponentMask(), all);
  const auto modes = restrict_constant_modes(all, owned);
  TrilinosWrappers::PreconditionAMG amg;
  amg.initialize(k, elastic_amg_data(higher_order_elements, modes));
  SolverControl control(20000, std::max(1e-300, tolerance * bn));
  SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
  cg.solve(k, x, b, amg);
  return control.last_step();
}

} // namespace airgrain::chain
