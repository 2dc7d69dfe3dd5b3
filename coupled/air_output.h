#pragma once
// Air fields for ParaView: one HDF5 file per snapshot (cell-centred gauge pressure, air fraction,
// velocity in Cartesian components) and an XDMF time series on the grid of the air cells: 3D
// co-rectilinear for the slab, curvilinear (3DSMesh, corners stored in each snapshot) for the
// cylindrical grid of the sector and the annulus.
#include <string>
#include <vector>

#include "coupled/air_solver.h"

namespace airgrain {

struct AirSnapshot {
  double time;
  std::string file; // relative to the XDMF file
};

void write_air_field(const std::string& h5_path, const AirSolver& air, double time);
std::string air_xdmf(const AirGrid& grid, const std::vector<AirSnapshot>& snapshots);
// Mean gauge pressure of the lowest cell layer (under the bed), Pa.
double floor_layer_pressure(const AirSolver& air);

} // namespace airgrain
