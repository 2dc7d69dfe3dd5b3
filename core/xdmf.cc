#include "core/xdmf.h"

#include <cstdio>

namespace airgrain {

std::string particle_xdmf(const std::vector<XdmfSnapshot>& snapshots,
                          const std::vector<XdmfAttribute>& attributes) {
  std::string x =
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  char buf[512];
  for (const auto& s : snapshots) {
    const unsigned long n = static_cast<unsigned long>(s.n_particles);
    std::snprintf(buf, sizeof buf,
                  "   <Grid Name=\"grains\" GridType=\"Uniform\">\n"
                  "    <Time Value=\"%.10g\"/>\n"
                  "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%lu\"/>\n"
                  "    <Geometry GeometryType=\"XYZ\">\n"
                  "     <DataItem Dimensions=\"%lu 3\" NumberType=\"Float\" Precision=\"8\" "
                  "Format=\"HDF\">%s:/position</DataItem>\n"
                  "    </Geometry>\n",
                  s.time, n, n, s.h5_file.c_str());
    x += buf;
    for (const auto& a : attributes) {
      if (a.components == 3)
        std::snprintf(buf, sizeof buf,
                      "    <Attribute Name=\"%s\" AttributeType=\"Vector\" Center=\"Node\">\n"
                      "     <DataItem Dimensions=\"%lu 3\" NumberType=\"%s\" Precision=\"8\" "
                      "Format=\"HDF\">%s:/%s</DataItem>\n    </Attribute>\n",
                      a.name.c_str(), n, a.number_type.c_str(), s.h5_file.c_str(), a.name.c_str());
      else
        std::snprintf(buf, sizeof buf,
                      "    <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Node\">\n"
                      "     <DataItem Dimensions=\"%lu\" NumberType=\"%s\" Precision=\"8\" "
                      "Format=\"HDF\">%s:/%s</DataItem>\n    </Attribute>\n",
                      a.name.c_str(), n, a.number_type.c_str(), s.h5_file.c_str(), a.name.c_str());
      x += buf;
    }
    x += "   </Grid>\n";
  }
  x += "  </Grid>\n </Domain>\n</Xdmf>\n";
  return x;
}

} // namespace airgrain
