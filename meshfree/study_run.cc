#include "meshfree/study_run.h"

#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include <deal.II/base/parameter_handler.h>

#include "analysis/plot.h"
#include "core/exit_codes.h"
#include "core/number_list.h"
#include "core/parameters.h"
#include "core/run_directory.h"
#include "core/series_csv.h"
#include "meshfree/fine_coarse_run.h"
#include "meshfree/linear_solver_choice.h"
#include "meshfree/periodic_array.h"
#include "meshfree/study_failures.h"

namespace airgrain::meshfree {

namespace {

void declare(dealii::ParameterHandler& prm) {
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::List;
  prm.enter_subsection("Periodic array");
  prm.declare_entry("solid fraction", "0.125", Double(0.027, 0.5236),
                    "sphere volume fraction of the simple cubic array (range of Zick & Homsy's "
                    "Table 2)");
  prm.declare_entry("nodes per diameter", "4, 6", List(Double(2, 40)),
                    "node spacings to run, as nodes per sphere diameter");
  prm.declare_entry("stencil orders", "2, 3", List(Integer(2, 4)),
                    "GMLS polynomial orders to run (2..4; the Laplacian needs >= 2)");
  prm.declare_entry("seed", "1", Integer(0), "seed of the node jitter");
  prm.declare_entry("surface layers", "1", Integer(0, 3),
                    "layers of pore nodes along the sphere normals (0: lattice nodes only)");
  prm.declare_entry("surface pressure", "extrapolation",
                    dealii::Patterns::Selection("extrapolation|normal momentum"),
                    "pressure at surface nodes: GMLS extrapolation from the pore nodes, or the "
                    "normal momentum equation (the first version; does not converge in 3D)");
  prm.declare_entry("pressure stabilization", "consistent",
                    dealii::Patterns::Selection("consistent|laplacian near surfaces"),
                    "continuity at the pore nodes: the residual-based div u - (tau/rho)(Lap p - "
                    "div grad p) = 0 everywhere, or div u - f (tau/rho) Lap p = 0 at the pore "
                    "nodes next to the sphere (f: near-surface stabilization factor; the "
                    "chain scene's choice, docs/meshfree.md §7f)");
  prm.declare_entry("near-surface stabilization factor", "2", Double(0.5, 100),
                    "f of laplacian near surfaces");
  prm.declare_entry("linear solver", "direct",
                    dealii::Patterns::Selection(linear_solver_names(true)),
                    "UMFPACK LU; Trilinos GMRES with Ifpack ILU(2) or ML AMG on the whole system; "
                    "or FGMRES with the block-triangular preconditioner (ML AMG on the velocity "
                    "block and on an approximate pressure Schur complement, "
                    "meshfree/block_preconditioner.h)");
  prm.declare_entry("steady Schur approximation", "least squares commutator",
                    dealii::Patterns::Selection(steady_schur_names()), steady_schur_help());
  prm.declare_entry("reynolds number", "0", Double(0, 10),
                    "0: Stokes only; > 0: also a steady Navier-Stokes run at each spacing and "
                    "order, Re = rho U d / mu about this value (rho from the Stokes U; the "
                    "iteration diverges above ~10, docs/meshfree.md §5b); writes "
                    "study_reynolds.csv and study_reynolds.png");
  prm.leave_subsection();
  declare_fine_coarse(prm);
}

} // namespace

int run_study(const CommandLine& cl) {
  dealii::ParameterHandler prm;
  declare(prm);
  if (cl.print_parameters) {
    print_parameter_documentation(prm, std::cout);
    return exit_done;
  }
  parse_parameters(prm, cl.case_file, cl.overrides);
  const std::string out = cl.output_dir.empty() ? "meshfree-study" : cl.output_dir;
  const auto policy = cl.overwrite ? RunDirectory::Policy::overwrite : RunDirectory::Policy::fresh;
  RunDirectory::check_usable(out, policy);
  if (fine_coarse_requested(prm)) {
    RunDirectory dir(out, policy);
    write_file_atomically(dir.file("parameters.prm"), parameters_as_prm(prm));
    return run_fine_coarse(prm, dir.path(), cl.quiet);
  }
  prm.enter_subsection("Periodic array");
  PeriodicArrayCase base;
  base.solid_fraction = prm.get_double("solid fraction");
  base.seed = static_cast<unsigned>(prm.get_integer("seed"));
  base.surface_layers = static_cast<int>(prm.get_integer("surface layers"));
  base.wall_pressure = prm.get("surface pressure") == "extrapolation"
                           ? WallPressure::extrapolation
                           : WallPressure::normal_momentum;
  base.pressure_stabilization = prm.get("pressure stabilization") == "consistent"
                                    ? PressureStabilization::consistent
                                    : PressureStabilization::laplacian_near_surfaces;
  base.near_surface_stabilization = prm.get_double("near-surface stabilization factor");
  base.solver = linear_solver_from_name(prm.get("linear solver"));
  base.steady_schur = steady_schur_from_name(prm.get("steady Schur approximation"));
  const double reynolds = prm.get_double("reynolds number");
  const auto npd = number_list(prm.get("nodes per diameter"));
  const auto orders = number_list(prm.get("stencil orders"));
  prm.leave_subsection();
  RunDirectory dir(out, policy);
  write_file_atomically(dir.file("parameters.prm"), parameters_as_prm(prm));
  SeriesCsv csv(dir.file("study.csv"),
                {"solid_fraction", "nodes_per_diameter", "order", "nodes", "drag_factor_K",
                 "K_zick_homsy", "relative_error", "K_face_flux", "K_momentum",
                 "force_balance_error", "wall_s", "node_solves_per_s"});
  const double reference = zick_homsy_simple_cubic(base.solid_fraction);
  // accuracy against cost (issue #7, item 7): one series per stencil order
  analysis::Plot error_plot("MESH-FREE SPHERE ARRAY: DRAG ERROR", "NODES PER DIAMETER",
                            "|K/K_ZICK-HOMSY - 1|");
  analysis::Plot cost_plot("MESH-FREE SPHERE ARRAY: ERROR AGAINST WALL TIME", "WALL TIME (S)",
                           "|K/K_ZICK-HOMSY - 1|");
  analysis::Plot rate_plot("MESH-FREE STOKES SOLVE: NODES PER SECOND", "NODES",
                           "NODES / WALL SECOND");
  error_plot.log_x().log_y();
  cost_plot.log_x().log_y();
  rate_plot.log_x().log_y();
  std::unique_ptr<SeriesCsv> re_csv;
  if (reynolds > 0)
    re_csv = std::make_unique<SeriesCsv>(
        dir.file("study_reynolds.csv"),
        std::vector<std::string>{"solid_fraction", "nodes_per_diameter", "order", "nodes",
                                 "reynolds", "drag_factor_K", "K_over_K_stokes",
                                 "force_balance_error", "picard_iterations", "wall_s",
                                 "node_iterations_per_s"});
  analysis::Plot re_plot("MESH-FREE SPHERE ARRAY: INERTIAL RISE OF THE DRAG", "NODES PER DIAMETER",
                         "K(RE)/K(0) - 1");
  // a solve that fails is recorded and the sweep goes on (meshfree/study_failures.h)
  StudyFailures failures(dir.file("failures.csv"), {"order", "nodes_per_diameter"}, cl.quiet);
  int colour = 0;
  for (double m : orders) {
    std::vector<double> re_x, re_rise;
    std::vector<double> xs, errs, walls, nodes, rates;
    for (double n : npd) {
      PeriodicArrayCase c = base;
      c.order = static_cast<int>(m);
      c.nodes_per_diameter = n;
      PeriodicArrayResult r;
      if (!failures.attempt({m, n}, "stokes", [&] { r = periodic_array_drag(c); })) continue;
      const double err = r.drag_factor / reference - 1;
      csv.row({c.solid_fraction, n, m, double(r.nodes), r.drag_factor, reference, err,
               r.drag_factor_face_flux, r.drag_factor_momentum, r.force_balance_error,
               r.wall_seconds, r.nodes / r.wall_seconds});
      if (!cl.quiet)
        std::printf("order %d, %.1f nodes/diameter: %zu nodes, K = %.4f (Zick & Homsy %.3f, "
                    "error %+.1f %%), momentum balance %.1f %%, %.2f s\n",
                    c.order, n, r.nodes, r.drag_factor, reference, 100 * err,
                    100 * r.force_balance_error, r.wall_seconds);
      if (reynolds > 0) {
        PeriodicArrayCase cr = c;
        cr.reynolds = reynolds;
        cr.density_updates = 0;
        cr.relaxation = 0.7;
        cr.refactorization_interval = 3;
        PeriodicArrayResult rr;
        if (failures.attempt({m, n}, "reynolds", [&] { rr = periodic_array_drag(cr); })) {
          const double rise = rr.drag_factor / r.drag_factor;
          re_csv->row({c.solid_fraction, n, m, double(rr.nodes), rr.reynolds, rr.drag_factor, rise,
                       rr.force_balance_error, double(rr.picard_iterations), rr.wall_seconds,
                       rr.nodes * rr.picard_iterations / rr.wall_seconds});
          if (!cl.quiet)
            std::printf("  Re %.2f: K = %.4f, K/K(0) = %.4f, %d Picard iterations, %.2f s\n",
                        rr.reynolds, rr.drag_factor, rise, rr.picard_iterations, rr.wall_seconds);
          re_x.push_back(n);
          re_rise.push_back(rise - 1);
        }
      }
      xs.push_back(n);
      errs.push_back(std::abs(err));
      walls.push_back(r.wall_seconds);
      nodes.push_back(double(r.nodes));
      rates.push_back(r.nodes / r.wall_seconds);
    }
    const std::string name = "ORDER " + std::to_string(static_cast<int>(m));
    error_plot.add_points(xs, errs, name, colour);
    cost_plot.add_points(walls, errs, name, colour);
    rate_plot.add_points(nodes, rates, name, colour);
    if (reynolds > 0) re_plot.add_points(re_x, re_rise, name, colour);
    ++colour;
  }
  error_plot.write_png(dir.file("study_error.png"));
  cost_plot.write_png(dir.file("study_cost.png"));
  rate_plot.write_png(dir.file("study_nodes_per_second.png"));
  if (reynolds > 0) re_plot.write_png(dir.file("study_reynolds.png"));
  return failures.finish();
}

} // namespace airgrain::meshfree
