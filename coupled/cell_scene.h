#pragma once
// Builds the vibrated cell of the paper as a DEM scene: walls, periodic boundaries, the fill, and
// the vibration (cell frame: g_eff(t); or moving walls), from CellParameters.
#include <memory>
#include <string>

#include "coupled/cell_parameters.h"
#include "granular/dem_system.h"
#include "granular/fill.h"

namespace airgrain {

struct CellScene {
  std::unique_ptr<DemSystem> system;
  FillResult fill;
  TimeFunction cell_motion; // z(t) of the cell in the lab (for reports and the cell-frame view)
  // Bounding region used by the watchdog to detect lost grains.
  double r_min = 0, r_max = 0, z_min = 0, z_max = 0;
  bool radial = true; // annulus/sector: r bounds; slab: y bounds in [r_min, r_max]
  int floor_wall = -1;
  std::string describe() const;
};

// Walls and periodicity of the cell (no grains). Throws InputError on impossible settings.
CellScene make_cell_scene(const CellParameters& p);
// Adds the grains: fills the cell to H0 at the solid fraction (or imports the dump).
void add_cell_grains(CellScene& scene, const CellParameters& p);
// Vertical position of grain i in the cell frame (subtracting the wall motion in the lab frame).
double cell_frame_z(const CellScene& scene, double z, double t);

} // namespace airgrain
