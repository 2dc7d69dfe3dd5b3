#pragma once
// The pressure-correction equation of the air step, -div(a grad dp) = rhs on the cell centres of
// an AirGrid (7-point stencil, face coefficients a >= 0, Dirichlet dp = 0 on open sides, no flux
// through walls, periodic wrap; finite volumes with the grid's metric, so the same matrix serves
// the cartesian slab and the cylindrical sector/annulus: each row is the cell's flux balance sum_f
// a_f A_f (dp - dp_nb)/dist_f = V rhs, symmetric), solved by conjugate gradients preconditioned
// with algebraic multigrid (Trilinos ML through deal.II's TrilinosWrappers). A closed or fully
// periodic grid pins one cell (a consistent right-hand side then gives the solution up to the
// constant).
#include <memory>
#include <vector>

#include "coupled/air_grid.h"

namespace airgrain {

class PressurePoisson {
public:
  explicit PressurePoisson(const AirGrid& grid);
  ~PressurePoisson();
  PressurePoisson(const PressurePoisson&) = delete;
  PressurePoisson& operator=(const PressurePoisson&) = delete;

  // coefficient[c][face] on the faces of component c (as FaceFields::c); solves into dp.
  // Rebuilds the AMG hierarchy every `amg_rebuild_interval` calls (the coefficients change
  // slowly with the air fraction). Returns the CG iteration count.
  int solve(const FaceFields& coefficient, const std::vector<double>& rhs, std::vector<double>& dp,
            double relative_tolerance);
  int amg_rebuild_interval = 1;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace airgrain
