#pragma once
// Snapshots and checkpoints of a DemSystem in HDF5.
//  - snapshot: /id, /position, /radius, /velocity, /angular_velocity, /force (+ /contacts/...),
//    attribute time: what ParaView (through the XDMF index) and airgrain-analyze read;
//  - checkpoint: everything the time loop needs to continue the same trajectory bit for bit
//    (grain state with forces, time, step, contact and wall histories).
#include <string>

namespace airgrain {

class DemSystem;
class Hdf5File;

void write_snapshot(Hdf5File& f, const DemSystem& sys, bool with_contacts = true);
void write_checkpoint_state(Hdf5File& f, const DemSystem& sys);
// Restores grains, time and histories into `sys` (walls, settings and periodicity come from the
// scene); call sys.setup(true) afterwards.
void read_checkpoint_state(const Hdf5File& f, DemSystem& sys);

} // namespace airgrain
