#include "granular/dump_io.h"

#include "core/input_error.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace airgrain {

DumpFrame read_dump(const std::string& path, bool last) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "dump file", path, "an existing LIGGGHTS/LAMMPS text dump");
  DumpFrame frame, current;
  bool have = false;
  std::string line;
  long lineno = 0;
  auto next = [&](const char* what) {
    if (!std::getline(in, line))
      throw InputError(path, std::string("line ") + std::to_string(lineno + 1), "end of file",
                       what);
    ++lineno;
  };
  while (std::getline(in, line)) {
    ++lineno;
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      if (have && !last) break;
      current = DumpFrame{};
      next("a timestep number");
      current.timestep = std::stoll(line);
    } else if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      next("the number of atoms");
      current.grains.reserve(std::stoul(line));
    } else if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      current.boundary = line.size() > 17 ? line.substr(17) : "ff ff ff";
      for (int d = 0; d < 3; ++d) {
        next("box bounds lo hi");
        std::istringstream ss(line);
        ss >> current.box_lo[d] >> current.box_hi[d];
      }
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      std::istringstream hs(line.substr(11));
      std::vector<std::string> cols;
      for (std::string c; hs >> c;) cols.push_back(c);
      std::map<std::string, int> at;
      for (std::size_t k = 0; k < cols.size(); ++k) at[cols[k]] = int(k);
      for (const char* req : {"id", "x", "y", "z"})
        if (!at.count(req))
          throw InputError(path, "ITEM: ATOMS (line " + std::to_string(lineno) + ")", line,
                           std::string("columns including '") + req + "'");
      if (!at.count("radius") && !at.count("diameter"))
        throw InputError(path, "ITEM: ATOMS (line " + std::to_string(lineno) + ")", line,
                         "a 'radius' or 'diameter' column");
      const std::size_t n = current.grains.capacity();
      std::vector<double> val(cols.size());
      for (std::size_t i = 0; i < n; ++i) {
        next("an atom line");
        std::istringstream ss(line);
        for (std::size_t k = 0; k < cols.size(); ++k)
          if (!(ss >> val[k]))
            throw InputError(path, "line " + std::to_string(lineno), line,
                             std::to_string(cols.size()) + " numbers");
        auto get = [&](const char* c, double def) {
          auto it = at.find(c);
          return it == at.end() ? def : val[it->second];
        };
        DumpGrain g;
        g.id = std::llround(get("id", 0));
        g.type = int(std::lround(get("type", 1)));
        g.x = {get("x", 0), get("y", 0), get("z", 0)};
        g.v = {get("vx", 0), get("vy", 0), get("vz", 0)};
        g.omega = {get("omegax", 0), get("omegay", 0), get("omegaz", 0)};
        g.radius = at.count("radius") ? get("radius", 0) : 0.5 * get("diameter", 0);
        g.density = get("density", 0);
        if (!(g.radius > 0))
          throw InputError(path, "line " + std::to_string(lineno) + " radius",
                           std::to_string(g.radius), "a positive radius");
        current.grains.push_back(g);
      }
      frame = current;
      have = true;
    }
  }
  if (!have) throw InputError(path, "ITEM: ATOMS", "(missing)", "at least one dump frame");
  return frame;
}

void write_dump(const std::string& path, const Particles& p, std::int64_t timestep, const Vec3& lo,
                const Vec3& hi, const std::string& boundary) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  std::fprintf(f, "ITEM: TIMESTEP\n%lld\nITEM: NUMBER OF ATOMS\n%zu\nITEM: BOX BOUNDS %s\n",
               static_cast<long long>(timestep), p.n_local(), boundary.c_str());
  for (int d = 0; d < 3; ++d) std::fprintf(f, "%.17g %.17g\n", lo[d], hi[d]);
  std::fprintf(f, "ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz radius\n");
  for (std::size_t i = 0; i < p.n_local(); ++i)
    std::fprintf(f, "%lld 1 %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                 static_cast<long long>(p.id[i]), p.x[i].x, p.x[i].y, p.x[i].z, p.v[i].x, p.v[i].y,
                 p.v[i].z, p.omega[i].x, p.omega[i].y, p.omega[i].z, p.radius[i]);
  std::fclose(f);
}

void write_lammps_data(const std::string& path, const Particles& p, const Vec3& lo, const Vec3& hi,
                       double density) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  std::fprintf(f, "airgrain packing\n\n%zu atoms\n1 atom types\n\n", p.n_local());
  std::fprintf(f, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\nAtoms\n\n",
               lo.x, hi.x, lo.y, hi.y, lo.z, hi.z);
  for (std::size_t i = 0; i < p.n_local(); ++i)
    std::fprintf(f, "%lld 1 %.17g %.17g %.17g %.17g %.17g\n", static_cast<long long>(p.id[i]),
                 2 * p.radius[i], density, p.x[i].x, p.x[i].y, p.x[i].z);
  std::fprintf(f, "\nVelocities\n\n");
  for (std::size_t i = 0; i < p.n_local(); ++i)
    std::fprintf(f, "%lld %.17g %.17g %.17g %.17g %.17g %.17g\n", static_cast<long long>(p.id[i]),
                 p.v[i].x, p.v[i].y, p.v[i].z, p.omega[i].x, p.omega[i].y, p.omega[i].z);
  std::fclose(f);
}

} // namespace airgrain
