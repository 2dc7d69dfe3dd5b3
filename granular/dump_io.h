#pragma once
// LIGGGHTS/LAMMPS text formats, so packings move both ways:
//  - dumps, "ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz radius" (any column order;
//    id, x, y, z and radius (or diameter) are required, the rest default to 0 / type 1);
//  - data files (atom_style sphere: "id type diameter density x y z", Velocities "id vx vy vz
//    wx wy wz") for LIGGGHTS `read_data`.
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec3.h"
#include "granular/particles.h"

namespace airgrain {

struct DumpGrain {
  std::int64_t id = 0;
  int type = 1;
  Vec3 x{}, v{}, omega{};
  double radius = 0;
  double density = 0; // 0 when the dump has none
};

struct DumpFrame {
  std::int64_t timestep = 0;
  Vec3 box_lo{}, box_hi{};
  std::string boundary = "ff ff ff";
  std::vector<DumpGrain> grains;
};

// Reads the first frame (or the last one when `last` is set). Throws InputError naming the file,
// the line and what was expected.
DumpFrame read_dump(const std::string& path, bool last = false);
void write_dump(const std::string& path, const Particles& p, std::int64_t timestep,
                const Vec3& box_lo, const Vec3& box_hi, const std::string& boundary = "ff ff ff");
void write_lammps_data(const std::string& path, const Particles& p, const Vec3& box_lo,
                       const Vec3& box_hi, double density);

} // namespace airgrain
