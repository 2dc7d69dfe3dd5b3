#include "coupled/air_output.h"

#include <cmath>
#include <sstream>

#include "core/hdf5_file.h"

namespace airgrain {

void write_air_field(const std::string& path, const AirSolver& air, double time) {
  const AirGrid& g = air.grid();
  std::vector<Vec3> vel(g.n_cells());
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        // Cartesian components (cylindrical grid: at the cell centre's polar angle)
        const double th = g.node_coordinate(-1, 0, i);
        vel[g.cell_index(i, j, k)] =
            g.to_cartesian(air.cell_velocity(i, j, k), std::cos(th), std::sin(th));
      }
  Hdf5File f(path, Hdf5File::Mode::create);
  f.write_attribute("time", time);
  f.write("/pressure", air.p);
  f.write("/air_fraction", air.phi_cell);
  f.write("/velocity", vel);
  if (g.cylindrical()) {
    // the cell corners in Cartesian coordinates (XDMF 3DSMesh, x fastest)
    std::vector<Vec3> nodes;
    nodes.reserve(std::size_t(g.n[0] + 1) * (g.n[1] + 1) * (g.n[2] + 1));
    for (int k = 0; k <= g.n[2]; ++k)
      for (int j = 0; j <= g.n[1]; ++j)
        for (int i = 0; i <= g.n[0]; ++i) {
          const double th = g.origin[0] + i * g.h[0], r = g.origin[1] + j * g.h[1];
          nodes.push_back({r * std::cos(th), r * std::sin(th), g.origin[2] + k * g.h[2]});
        }
    f.write("/grid_nodes", nodes);
  }
}

std::string air_xdmf(const AirGrid& g, const std::vector<AirSnapshot>& snaps) {
  std::ostringstream o;
  o.precision(12);
  const std::size_t n = g.n_cells();
  o << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"2.0\">\n<Domain>\n"
    << "<Grid Name=\"air\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const AirSnapshot& s : snaps) {
    o << "<Grid Name=\"air\" GridType=\"Uniform\">\n<Time Value=\"" << s.time << "\"/>\n";
    const std::string dims = std::to_string(g.n[2] + 1) + " " + std::to_string(g.n[1] + 1) + " " +
                             std::to_string(g.n[0] + 1);
    if (g.cylindrical()) { // curvilinear: the corners from the snapshot
      o << "<Topology TopologyType=\"3DSMesh\" Dimensions=\"" << dims << "\"/>\n"
        << "<Geometry GeometryType=\"XYZ\">\n<DataItem Format=\"HDF\" NumberType=\"Float\" "
        << "Precision=\"8\" Dimensions=\"" << dims << " 3\">" << s.file
        << ":/grid_nodes</DataItem>\n</Geometry>\n";
    } else {
      o << "<Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" << dims << "\"/>\n"
        << "<Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
        << "<DataItem Format=\"XML\" Dimensions=\"3\">" << g.origin.z << " " << g.origin.y << " "
        << g.origin.x << "</DataItem>\n"
        << "<DataItem Format=\"XML\" Dimensions=\"3\">" << g.h[2] << " " << g.h[1] << " " << g.h[0]
        << "</DataItem>\n</Geometry>\n";
    }
    const char* scalars[] = {"pressure", "air_fraction"};
    for (const char* a : scalars)
      o << "<Attribute Name=\"" << a << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
        << "<DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"" << g.n[2]
        << " " << g.n[1] << " " << g.n[0] << "\">" << s.file << ":/" << a
        << "</DataItem>\n</Attribute>\n";
    o << "<Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Cell\">\n"
      << "<DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"" << g.n[2]
      << " " << g.n[1] << " " << g.n[0] << " 3\">" << s.file << ":/velocity"
      << "</DataItem>\n</Attribute>\n</Grid>\n";
    (void)n;
  }
  o << "</Grid>\n</Domain>\n</Xdmf>\n";
  return o.str();
}

double floor_layer_pressure(const AirSolver& air) {
  const AirGrid& g = air.grid();
  double s = 0, v = 0; // volume-weighted (cylindrical cells grow with r)
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i) {
      s += air.p[g.cell_index(i, j, 0)] * g.volume(-1, j);
      v += g.volume(-1, j);
    }
  return s / v;
}

} // namespace airgrain
