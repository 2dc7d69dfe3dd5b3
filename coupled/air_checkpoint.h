#pragma once
// The air part of an airgrain-cell checkpoint (DESIGN.md §5): the air solver's past steps
// (velocity now and before, pressure, air fraction now and at the two past steps, BDF history
// length and step), the coupling's momentum totals, and the grid it was computed on. With the
// DEM's checkpoint (granular/dem_state_io.h, which holds the grains' fluid load) a restarted run
// continues the same trajectory bit for bit.
#include <string>

#include "coupled/air_coupling.h"

namespace airgrain {

class Hdf5File;

void write_air_checkpoint(Hdf5File& f, const AirCoupling& coupling);
bool has_air_checkpoint(const Hdf5File& f);
// Restores into `coupling` (built on the grid of the run's parameters); `checkpoint` names the
// file in errors: a checkpoint without air, or of another grid, is bad input (exit 2).
void read_air_checkpoint(const Hdf5File& f, const std::string& checkpoint, DemSystem& dem,
                         AirCoupling& coupling);

} // namespace airgrain
