#pragma once
// XDMF index for a time series of particle snapshots in HDF5, which ParaView opens directly
// (File > Open > particles.xdmf, reader "XDMF Reader"); render as points, or spheres with the
// "Point Gaussian" representation scaled by the radius array.
#include <string>
#include <vector>

namespace airgrain {

struct XdmfSnapshot {
  double time;
  std::string h5_file; // relative to the XDMF file
  std::size_t n_particles;
};

struct XdmfAttribute {
  std::string name;
  int components;                    // 1 or 3
  std::string number_type = "Float"; // Float (8 bytes) or Int (8 bytes)
};

// The XDMF text for a temporal collection of polyvertex snapshots; datasets named
// "/position" (N x 3) and "/<attribute name>" in each HDF5 file.
std::string particle_xdmf(const std::vector<XdmfSnapshot>& snapshots,
                          const std::vector<XdmfAttribute>& attributes);

} // namespace airgrain
