// Validation of the 3D cross-flow air solver (vms_chain/cross_flow.h) on the CGAL tetrahedral
// mesh (vms_chain/cross_flow_mesh.h). Figures and commands: docs/chain.md §7b.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "vms_chain/axisymmetric_flow.h"
#include "vms_chain/cross_flow.h"

using namespace airgrain::chain;

namespace {

double env(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v ? std::atof(v) : fallback;
}

// Stokes flow past a sphere of radius a on the axis of a cylinder of diameter D = d / lambda: the
// frame of the sphere moving at U along the tube at rest (u = U on the inlet and the mantle,
// traction-free outlet).
CrossFlowResult sphere_in_cylinder(double lambda, double h_bead, double h_far, double length) {
  const double a = 1.0, mu = 1.0, u = 1.0;
  CrossFlowSettings s;
  s.geometry.cylinder = true;
  s.geometry.cylinder_radius = a / lambda;
  s.geometry.y_lo = -length * 2 * a / lambda, s.geometry.y_hi = length * 2 * a / lambda;
  s.geometry.centres = {{0, 0, 0}};
  s.geometry.bead_radius = a;
  s.geometry.bead_size = h_bead * a;
  s.geometry.far_size = h_far * a;
  s.geometry.growth = 0.35;
  s.density = 1, s.viscosity = mu;
  s.stokes = true;
  s.drive = CrossFlowDrive::uniform_stream;
  s.stream_velocity = u;
  CrossFlow flow(s);
  return flow.solve();
}

} // namespace

TEST(CrossFlowValidation, StokesSphereInCylinder) {
  const double lambda = 0.2;
  const CrossFlowResult r =
      sphere_in_cylinder(lambda, env("CF_HB", 0.2), env("CF_HF", 1.0), env("CF_L", 2.0));
  ASSERT_TRUE(r.converged) << r.message;
  const double k = r.bead_force[0].total[1] / (6 * M_PI);
  const double ks = (r.bead_force[0].pressure[1] + r.bead_force[0].viscous[1]) / (6 * M_PI);
  std::printf("cells %u dofs %u mesh %.2f s total %.2f s, %u FGMRES iterations; K reaction %.5f "
              "surface %.5f Bohlin %.5f Haberman-Sayre %.5f; lateral %.2e %.2e; bead faces %u, max "
              "|u| %.3f, flow rate %.4g\n",
              r.n_cells, r.n_dofs, r.mesh_seconds, r.wall_seconds, r.linear_iterations, k, ks,
              bohlin_wall_factor(lambda), haberman_sayre_wall_factor(lambda),
              r.bead_force[0].total[0] / (6 * M_PI), r.bead_force[0].total[2] / (6 * M_PI),
              r.n_bead_faces, r.max_velocity, r.flow_rate);
  // 3 %: the tolerance against the published wall factor.
  EXPECT_NEAR(k / bohlin_wall_factor(lambda), 1.0, 0.03);
}

// A short chain (3 touching beads, the paper's sigma and overlap, necks 0.3 R) across a channel
// with no-slip side walls, Stokes, Delta p = 20 Pa: the y momentum balance of the channel,
// Delta p A = sum of the bead forces + the wall shear (Stokes: no momentum flux), from the
// consistent reactions and, independently, from the surface integrals of the traction.
TEST(CrossFlowValidation, ChannelMomentumBalance) {
  const double sigma = 330e-6, r = 0.5 * sigma, spacing = sigma * (1 - 2e-4);
  CrossFlowSettings s;
  CrossFlowGeometry& g = s.geometry;
  for (int i = 0; i < 3; ++i) g.centres.push_back({(i - 1) * spacing, 0, 0});
  g.bead_radius = r, g.neck_radius = 0.3 * r;
  g.x_lo = -spacing - r - 0.5 * sigma, g.x_hi = -g.x_lo;
  g.y_lo = -1.5 * sigma, g.y_hi = 1.5 * sigma, g.z_lo = -sigma, g.z_hi = sigma;
  g.bead_size = env("CF_HB", 0.35) * r, g.far_size = 1.5 * r, g.growth = 0.4;
  s.stokes = true;
  s.inlet_pressure = 20;
  s.slip_side_walls = false; // no-slip z walls: they carry shear
  s.slip_end_walls = true;
  CrossFlow flow(s);
  const CrossFlowResult res = flow.solve();
  ASSERT_TRUE(res.converged) << res.message;
  double beads = 0, beads_surface = 0;
  for (const CrossFlowForce& f : res.bead_force)
    beads += f.total[1], beads_surface += f.pressure[1] + f.viscous[1];
  const double load = s.inlet_pressure * res.inlet_area;
  const double exact_area = (g.x_hi - g.x_lo) * (g.z_hi - g.z_lo);
  const double balance = (beads + res.wall_reaction[1]) / load;
  const double balance_surface = (beads_surface + res.wall_force[1]) / load;
  std::printf("cells %u dofs %u, %.2f s; inlet area / exact %.6f; beads %.4e N (surface %.4e), "
              "walls %.4e N (surface %.4e); balance reaction %.6f surface %.5f; middle bead "
              "F_y %.4e N\n",
              res.n_cells, res.n_dofs, res.wall_seconds, res.inlet_area / exact_area, beads,
              beads_surface, res.wall_reaction[1], res.wall_force[1], balance, balance_surface,
              res.bead_force[1].total[1]);
  // the inlet is a plane with protected edges: its area is exact up to rounding
  EXPECT_NEAR(res.inlet_area / exact_area, 1.0, 1e-9);
  // consistent reactions: exact discrete balance, up to the FGMRES tolerance (1e-9 relative)
  EXPECT_NEAR(balance, 1.0, 1e-5);
  // surface integrals: the traction of P2-P1 is first order on the faces; 5 % at this mesh
  // (measured 2-4 % below; docs/chain.md §7b)
  EXPECT_NEAR(balance_surface, 1.0, 0.05);
  // the walls carry a share, and the flow is symmetric: F_x, F_z of the beads cancel
  EXPECT_GT(res.wall_reaction[1], 0.0);
  EXPECT_NEAR(res.bead_force[0].total[1] / res.bead_force[2].total[1], 1.0, 0.02);
}
