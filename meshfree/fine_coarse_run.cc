#include "meshfree/fine_coarse_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <sstream>
#include <vector>

#include "analysis/plot.h"
#include "core/number_list.h"
#include "core/series_csv.h"
#include "coupled/air_forces.h"
#include "meshfree/linear_solver_choice.h"
#include "meshfree/random_packing.h"
#include "meshfree/study_failures.h"

namespace airgrain::meshfree {

namespace {

constexpr DragModel closures[] = {DragModel::wen_yu, DragModel::ergun, DragModel::gidaspow,
                                  DragModel::di_felice, DragModel::beetstra};
constexpr const char* closure_names[] = {"wen_yu", "ergun", "gidaspow", "di_felice", "beetstra"};

// The wall time of one closure evaluation per grain: all grains, many repetitions, median of 5.
double closure_seconds_per_grain(DragModel m, double rho, double mu, double phi, double w, double d,
                                 int grains) {
  const int reps = 20000;
  std::vector<double> t;
  volatile double sink = 0;
  for (int trial = 0; trial < 5; ++trial) {
    const auto start = std::chrono::steady_clock::now();
    double acc = 0;
    for (int r = 0; r < reps; ++r)
      for (int g = 0; g < grains; ++g)
        acc += air_forces::drag_k(m, rho, mu, phi, w * (1 + 1e-9 * g), d);
    sink = sink + acc;
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
                (double(reps) * grains));
  }
  std::nth_element(t.begin(), t.begin() + 2, t.end());
  return t[2];
}

struct SampleStatistics {
  double mean = 0, std = 0, sem = 0, min = 0, max = 0;
};

// mean, sample standard deviation (n - 1; 0 for one value), standard error of the mean, range
SampleStatistics sample_statistics(const std::vector<double>& v) {
  SampleStatistics st;
  const double n = double(v.size());
  st.min = *std::min_element(v.begin(), v.end());
  st.max = *std::max_element(v.begin(), v.end());
  for (double x : v) st.mean += x / n;
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - st.mean) * (x - st.mean);
    st.std = std::sqrt(ss / (n - 1));
    st.sem = st.std / std::sqrt(n);
  }
  return st;
}

} // namespace

void declare_fine_coarse(dealii::ParameterHandler& prm) {
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::List;
  using dealii::Patterns::Selection;
  prm.enter_subsection("Fine against coarse");
  prm.declare_entry("run", "false", Bool(),
                    "run the fine-against-coarse comparison on a random packing instead of the "
                    "periodic-array study");
  prm.declare_entry("grains", "8", Integer(2, 64), "spheres in the periodic cube");
  prm.declare_entry("solid fraction", "0.3", Double(0.05, 0.45), "sphere volume fraction");
  prm.declare_entry("minimum gap", "0.1", Double(0, 0.5),
                    "smallest surface gap between spheres, fraction of the diameter");
  prm.declare_entry("packing seed", "1", List(Integer(0)),
                    "seeds of the sphere positions: one packing per seed, each at every node "
                    "spacing; with several, fine_coarse_seed_average.csv gives the mean, standard "
                    "deviation and range over the packings (8 packings of 8 spheres at solid "
                    "fraction 0.35 scatter by 12 % in -dp/dx, docs/meshfree.md §7)");
  prm.declare_entry("nodes per diameter", "4, 5, 6", List(Double(2, 20)),
                    "node spacings of the mesh-free runs, as nodes per sphere diameter");
  prm.declare_entry("stencil order", "2", Integer(2, 4), "GMLS polynomial order");
  prm.declare_entry("linear solver", "direct", Selection(linear_solver_names(false)),
                    "UMFPACK LU (its 32-bit indices run out from ~1e4 nodes at solid fraction "
                    "0.35-0.4, 10 nodes per diameter: 'out of memory' whatever the machine has, "
                    "docs/meshfree.md §6), or FGMRES with the block-triangular preconditioner "
                    "(docs/meshfree.md §5)");
  prm.declare_entry("steady Schur approximation", "least squares commutator",
                    Selection(steady_schur_names()), steady_schur_help());
  prm.leave_subsection();
}

bool fine_coarse_requested(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Fine against coarse");
  const bool run = prm.get_bool("run");
  prm.leave_subsection();
  return run;
}

int run_fine_coarse(dealii::ParameterHandler& prm, const std::string& dir, bool quiet) {
  prm.enter_subsection("Fine against coarse");
  RandomPackingCase base;
  base.grains = static_cast<int>(prm.get_integer("grains"));
  base.solid_fraction = prm.get_double("solid fraction");
  base.min_gap = prm.get_double("minimum gap");
  std::vector<unsigned> seeds;
  for (double v : number_list(prm.get("packing seed"))) seeds.push_back(static_cast<unsigned>(v));
  base.order = static_cast<int>(prm.get_integer("stencil order"));
  base.solver = linear_solver_from_name(prm.get("linear solver"));
  base.steady_schur = steady_schur_from_name(prm.get("steady Schur approximation"));
  const auto npd = number_list(prm.get("nodes per diameter"));
  prm.leave_subsection();
  // dimensionless as random_packing_flow: d = mu = 1, f = -dp/dx = 1, Stokes (rho = 1 enters the
  // closures' Reynolds number only, Re = U ~ 0.02)
  const double d = 1, mu = 1, rho = 1;
  std::vector<std::string> grain_cols{"packing_seed", "nodes_per_diameter", "grain", "x", "y", "z",
                                      "drag_meshfree"};
  std::vector<std::string> summary_cols{
      "packing_seed",       "nodes_per_diameter",   "nodes",
      "solid_fraction",     "superficial_velocity", "dp_dx_meshfree",
      "mean_drag_meshfree", "drag_spread_meshfree", "force_balance_error",
      "wall_s_meshfree"};
  std::vector<std::string> average_cols{"nodes_per_diameter", "packings", "mean_nodes",
                                        "mean_wall_s_meshfree"};
  for (const char* n : closure_names) {
    grain_cols.push_back(std::string("drag_") + n);
    summary_cols.push_back(std::string("dp_dx_") + n);
    summary_cols.push_back(std::string("wall_s_") + n);
    for (const char* stat : {"mean", "std", "sem", "min", "max"})
      average_cols.push_back(std::string("meshfree_over_") + n + "_" + stat);
  }
  SeriesCsv grains_csv(dir + "/fine_coarse.csv", grain_cols);
  // a packing whose solve fails is recorded and the others go on (meshfree/study_failures.h)
  StudyFailures failures(dir + "/failures.csv", {"packing_seed", "nodes_per_diameter"}, quiet);
  SeriesCsv summary_csv(dir + "/fine_coarse_summary.csv", summary_cols);
  analysis::Plot plot("FINE AGAINST COARSE: DRAG PER GRAIN", "GRAIN", "DRAG / MEAN ERGUN DRAG");
  int colour = 0;
  double beetstra_over_ergun = 1;
  constexpr std::size_t n_closures = std::size(closures);
  // ratio[closure][spacing][packing]: the mesh-free -dp/dx (= 1) over the closure's at the
  // mesh-free U, i.e. 1 / dp_closure
  std::vector<std::vector<std::vector<double>>> ratio(n_closures,
                                                      std::vector<std::vector<double>>(npd.size()));
  std::vector<double> nodes_sum(npd.size(), 0), wall_sum(npd.size(), 0);
  for (std::size_t s = 0; s < seeds.size(); ++s)
    for (std::size_t k = 0; k < npd.size(); ++k) {
      const double n = npd[k];
      RandomPackingCase c = base;
      c.packing_seed = seeds[s];
      c.nodes_per_diameter = n;
      RandomPackingResult r;
      if (!failures.attempt({double(seeds[s]), n}, "stokes", [&] { r = random_packing_flow(c); }))
        continue;
      const double phi = 1 - r.solid_fraction, w = r.superficial_velocity / phi;
      const double n_grains = c.grains, v_cell = std::pow(r.edge, 3);
      std::vector<double> drag_closure, dp_closure, wall_closure;
      for (DragModel m : closures) {
        // coarse model: F_d = k w on every grain (uniform air fraction); the air's momentum
        // balance phi (-dp/dx) V_cell = N k w
        const double kd = air_forces::drag_k(m, rho, mu, phi, w, d);
        drag_closure.push_back(kd * w);
        dp_closure.push_back(n_grains * kd * w / (phi * v_cell));
        wall_closure.push_back(closure_seconds_per_grain(m, rho, mu, phi, w, d, c.grains) *
                               c.grains);
      }
      for (std::size_t i = 0; i < n_closures; ++i)
        ratio[i][k].push_back(r.pressure_gradient / dp_closure[i]);
      nodes_sum[k] += double(r.nodes);
      wall_sum[k] += r.wall_seconds;
      std::vector<double> gx, gy;
      for (int g = 0; g < c.grains; ++g) {
        std::vector<double> row{double(seeds[s]),
                                n,
                                double(g),
                                r.grains[g].centre[0],
                                r.grains[g].centre[1],
                                r.grains[g].centre[2],
                                r.drag[g]};
        row.insert(row.end(), drag_closure.begin(), drag_closure.end());
        grains_csv.row(row);
        gx.push_back(g);
        gy.push_back(r.drag[g] / drag_closure[1]);
      }
      std::vector<double> srow{double(seeds[s]),
                               n,
                               double(r.nodes),
                               r.solid_fraction,
                               r.superficial_velocity,
                               r.pressure_gradient,
                               r.mean_drag,
                               r.drag_spread,
                               r.force_balance_error,
                               r.wall_seconds};
      for (std::size_t i = 0; i < dp_closure.size(); ++i) {
        srow.push_back(dp_closure[i]);
        srow.push_back(wall_closure[i]);
      }
      summary_csv.row(srow);
      // the per-grain picture shows the first packing
      if (s == 0) {
        beetstra_over_ergun = drag_closure[4] / drag_closure[1];
        plot.add_points(gx, gy, "MESH-FREE " + std::to_string(static_cast<int>(n)) + "/D",
                        colour++);
      }
      if (!quiet) {
        std::printf("packing seed %u, %.0f nodes/diameter: %zu nodes, U = %.5f, mean drag %.4f "
                    "(spread %.0f %%), momentum balance %.1f %%, %.1f s\n",
                    seeds[s], n, r.nodes, r.superficial_velocity, r.mean_drag,
                    100 * r.drag_spread / r.mean_drag, 100 * r.force_balance_error, r.wall_seconds);
        for (std::size_t i = 0; i < dp_closure.size(); ++i)
          std::printf("  %-10s drag %.4f, -dp/dx %.4f (mesh-free 1), %.2e s for all grains\n",
                      closure_names[i], drag_closure[i], dp_closure[i], wall_closure[i]);
      }
    }
  plot.add_line({0, base.grains - 1.0}, {1, 1}, "ERGUN (COARSE)", colour++);
  // the lattice-Boltzmann fit for random arrays, relative to Ergun (the same for every grain)
  plot.add_line({0, base.grains - 1.0}, {beetstra_over_ergun, beetstra_over_ergun},
                "BEETSTRA (COARSE)", colour);
  plot.write_png(dir + "/fine_coarse_drag.png");

  // the average over the packings at each spacing, and its picture: mesh-free over Beetstra's
  // lattice-Boltzmann fit and over Ergun, one point per packing
  SeriesCsv average_csv(dir + "/fine_coarse_seed_average.csv", average_cols);
  analysis::Plot seeds_plot("MESH-FREE PRESSURE DROP OVER THE CLOSURES, " +
                                std::to_string(seeds.size()) + " PACKINGS",
                            "NODES PER DIAMETER", "-DP/DX MESH-FREE / CLOSURE");
  // over the packings solved at each spacing (a spacing none was solved at: packings = 0, the
  // statistics NaN)
  std::vector<double> solved_npd, mean_beetstra, mean_ergun;
  bool first_points = true;
  for (std::size_t k = 0; k < npd.size(); ++k) {
    constexpr std::size_t ergun = 1, beetstra = 4; // in `closures`
    const std::size_t solved = ratio[ergun][k].size();
    const double m = double(solved);
    if (solved == 0) {
      std::vector<double> row(average_cols.size(), std::nan(""));
      row[0] = npd[k];
      row[1] = 0;
      average_csv.row(row);
      continue;
    }
    std::vector<double> row{npd[k], m, nodes_sum[k] / m, wall_sum[k] / m};
    std::vector<SampleStatistics> st;
    for (std::size_t i = 0; i < n_closures; ++i) {
      st.push_back(sample_statistics(ratio[i][k]));
      row.insert(row.end(), {st[i].mean, st[i].std, st[i].sem, st[i].min, st[i].max});
    }
    solved_npd.push_back(npd[k]);
    mean_beetstra.push_back(st[beetstra].mean);
    mean_ergun.push_back(st[ergun].mean);
    average_csv.row(row);
    seeds_plot.add_points(std::vector<double>(solved, npd[k]), ratio[beetstra][k],
                          first_points ? "PACKINGS / BEETSTRA" : "", 0);
    seeds_plot.add_points(std::vector<double>(solved, npd[k]), ratio[ergun][k],
                          first_points ? "PACKINGS / ERGUN" : "", 1);
    first_points = false;
    if (!quiet && seeds.size() > 1)
      std::printf("%.0f nodes/diameter, %zu of %zu packings: -dp/dx over Beetstra %.3f +- %.3f "
                  "(std), over Ergun %.3f +- %.3f\n",
                  npd[k], solved, seeds.size(), st[beetstra].mean, st[beetstra].std, st[ergun].mean,
                  st[ergun].std);
  }
  if (!solved_npd.empty()) {
    seeds_plot.add_line(solved_npd, mean_beetstra, "MEAN / BEETSTRA", 0);
    seeds_plot.add_line(solved_npd, mean_ergun, "MEAN / ERGUN", 1);
  }
  seeds_plot.add_line({npd.front(), npd.back()}, {1, 1}, "CLOSURE = MESH-FREE", 2);
  seeds_plot.write_png(dir + "/fine_coarse_seed_average.png");
  return failures.finish();
}

} // namespace airgrain::meshfree
