#pragma once
// Fine against coarse (issue #7, item 6): on one fixed random packing (meshfree/random_packing.h),
// the drag on every grain and the pressure drop from the mesh-free solver at several node spacings
// and from the coarse drag closures of airgrain-cell (coupled/air_forces.h: Wen-Yu, Ergun,
// Gidaspow, Di Felice), with the wall time each took. Chosen in a case file by
// `subsection Fine against coarse / set run = true`; writes fine_coarse.csv (one row per
// resolution and grain), fine_coarse_summary.csv, fine_coarse_drag.png and failures.csv.
#include <string>

#include <deal.II/base/parameter_handler.h>

namespace airgrain::meshfree {

void declare_fine_coarse(dealii::ParameterHandler& prm);
// true if the case asks for it (read inside the subsection)
bool fine_coarse_requested(dealii::ParameterHandler& prm);
// Returns the run's exit code: exit_done, or exit_failure if a packing's solve failed (it is
// listed in failures.csv and left out of the tables, averages and plots; the others are written).
int run_fine_coarse(dealii::ParameterHandler& prm, const std::string& directory, bool quiet);

} // namespace airgrain::meshfree
