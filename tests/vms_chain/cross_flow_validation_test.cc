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
