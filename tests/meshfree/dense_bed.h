#pragma once
// The dense bed of the small chain scene (cases/meshfree_chain_scene_small.prm) for the mesh-free
// tests: 60 grains (12 per row, 330 +- 33 um) settled by the DEM onto a floor, seen by the air with
// the scene's air radius factor 0.8, and the scene's cloud settings (6/d, stencil factor 2,
// periodic box with 4 d of headroom).
#include <algorithm>
#include <cmath>
#include <vector>

#include "granular/dem_system.h"
#include "granular/time_step.h"
#include "meshfree/assembly_bed.h"
#include "meshfree/moving_grains.h"

namespace airgrain::meshfree::test_beds {

struct Bed {
  std::vector<Grain<2>> grains;
  MovingCloudSettings<2> cloud;
  double height = 0; // m, box height
  double dem_dt = 0; // s, the DEM step (the scene's air steps are multiples of it)
};

// per_row 12: the small scene's 60 grains; larger: a wider bed of the same five rows
inline Bed settled_bed(int per_row = 12) {
  PlaneBedSettings b; // the small scene: 60 grains, 12 per row, 330 +- 33 um
  b.grains = 5 * per_row;
  b.width = per_row * (b.diameter + b.spread) * (1 + b.gap);
  b.floor = 0.5 * b.diameter;
  DemSettings ds;
  ds.grain_material.youngs_modulus = 5e7;
  ds.grain_material.density = b.density;
  ds.wall_material = ds.grain_material;
  const double r = 0.5 * (b.diameter - b.spread);
  const double mass = b.density * 4.0 / 3.0 * M_PI * r * r * r;
  const double e = effective_youngs_modulus(ds.grain_material, ds.grain_material);
  ds.dt = std::min(0.2 * rayleigh_time(r, ds.grain_material),
                   hertz_contact_time(0.5 * mass, 0.5 * r, e, 0.5) / 15);
  DemSystem dem(ds);
  dem.periodic.periodic[0] = true;
  dem.periodic.lo = {0, -1, -1};
  dem.periodic.hi = {b.width, 1, 1};
  dem.walls.push_back(Wall::plane("floor", {0, 0, b.floor}, {0, 0, 1}));
  const PlaneBed bed = fill_plane_bed(dem, b, 0.2);
  const double height = bed.top + 4 * b.diameter; // headroom 4 d, as the case file
  std::vector<Grain<2>> g(dem.particles.n_local());
  for (std::size_t i = 0; i < g.size(); ++i) {
    g[i].centre = Point<2>(dem.particles.x[i].x, dem.particles.x[i].z);
    g[i].radius = 0.8 * dem.particles.radius[i]; // the scene's air radius factor
  }
  Bed out;
  out.grains = g;
  out.cloud.cloud.box = Point<2>(b.width, height);
  out.cloud.cloud.spacing = b.diameter / 6;
  out.cloud.stencil_factor = 2;
  out.height = height;
  out.dem_dt = ds.dt;
  return out;
}

} // namespace airgrain::meshfree::test_beds
