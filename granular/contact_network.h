#pragma once
// The contact network as data, for the analysis tools (chains, stress, fabric): one entry per
// touching pair or grain-wall contact.
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec3.h"

namespace airgrain {

class DemSystem;
class Hdf5File;

struct Contact {
  std::int64_t id_i = -1;
  std::int64_t id_j = -1;  // -1 - w for wall w
  Vec3 normal{};           // unit, from j (or the wall) to i
  Vec3 branch{};           // x_i - x_j (minimum image), m; for walls: r_i n
  double overlap = 0;      // m
  double fn = 0;           // normal force magnitude, N
  double ft = 0;           // tangential force magnitude, N
  Vec3 tangential_force{}; // tangential force on grain i, N (on j: minus it)
  bool sliding = false;    // |F_t| = mu_c |F_n| at the last step
  double age = 0;          // time in contact, s
};

struct ContactNetwork {
  double time = 0;
  std::vector<Contact> contacts;
  bool is_wall(const Contact& c) const { return c.id_j < 0; }
};

ContactNetwork contact_network(const DemSystem& system, bool include_walls = true);

// HDF5 group layout written into each snapshot (datasets under /contacts/): id_i, id_j, normal,
// branch, overlap, fn, ft, tangential_force, sliding, age.
void write_contact_network(const ContactNetwork& net, Hdf5File& f);
ContactNetwork read_contact_network(const Hdf5File& f);

} // namespace airgrain
