#pragma once
// The air part of a mesh-free scene checkpoint (assembly.h's AirCheckpoint) in an HDF5 file,
// beside the DEM's own state (granular/dem_state_io.h): under /air/ the grains the node cloud was
// generated around (generated_centre N x 3 as (x, 0, z), generated_radius), the nodal fields as
// N x 3 (x, 0, z) like the snapshots (velocity, fine_scale, previous_velocity when the BDF2
// history is live) and pressure; attributes air_time, air_bdf_steps, regenerations, air_dt and
// air_steps. Reading throws on a missing dataset or attribute (the caller names the file).
#include "core/hdf5_file.h"
#include "meshfree/assembly.h"

namespace airgrain::meshfree {

void write_air_checkpoint(const AirCheckpoint& c, Hdf5File& f);
AirCheckpoint read_air_checkpoint(const Hdf5File& f);

} // namespace airgrain::meshfree
