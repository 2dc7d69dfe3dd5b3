#include "meshfree/assembly_checkpoint.h"

#include <string>
#include <vector>

#include "core/vec3.h"

namespace airgrain::meshfree {

namespace {

void write_plane_field(Hdf5File& f, const std::string& name,
                       const std::array<Eigen::VectorXd, 2>& u) {
  std::vector<Vec3> v(std::size_t(u[0].size()));
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = {u[0][i], 0, u[1][i]};
  f.write(name, v);
}

std::array<Eigen::VectorXd, 2> read_plane_field(const Hdf5File& f, const std::string& name) {
  const std::vector<Vec3> v = f.read_vec3(name);
  std::array<Eigen::VectorXd, 2> u;
  for (int k = 0; k < 2; ++k) u[k].resize(Eigen::Index(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) {
    u[0][Eigen::Index(i)] = v[i].x;
    u[1][Eigen::Index(i)] = v[i].z;
  }
  return u;
}

} // namespace

void write_air_checkpoint(const AirCheckpoint& c, Hdf5File& f) {
  std::vector<Vec3> centre;
  std::vector<double> radius;
  for (const Grain<2>& g : c.generated_at) {
    centre.push_back({g.centre[0], 0, g.centre[1]});
    radius.push_back(g.radius);
  }
  f.write("/air/generated_centre", centre);
  f.write("/air/generated_radius", radius);
  write_plane_field(f, "/air/velocity", c.air.u);
  write_plane_field(f, "/air/fine_scale", c.air.fine_scale);
  if (c.air.steps > 0) write_plane_field(f, "/air/previous_velocity", c.air.u_old);
  f.write("/air/pressure", std::vector<double>(c.air.p.data(), c.air.p.data() + c.air.p.size()));
  f.write_attribute("air_time", c.air.time);
  f.write_attribute("air_bdf_steps", std::int64_t(c.air.steps));
  f.write_attribute("regenerations", std::int64_t(c.air.regenerations));
  f.write_attribute("air_dt", c.dt_air);
  f.write_attribute("air_steps", std::int64_t(c.air_steps));
  // the lattice seed of the cloud (a cloud check may have changed it, moving_grains.h)
  f.write("/air/cloud_seed", std::vector<std::int64_t>{c.air.cloud_seed});
}

AirCheckpoint read_air_checkpoint(const Hdf5File& f) {
  AirCheckpoint c;
  const std::vector<Vec3> centre = f.read_vec3("/air/generated_centre");
  const std::vector<double> radius = f.read_doubles("/air/generated_radius");
  for (std::size_t g = 0; g < centre.size() && g < radius.size(); ++g) {
    Grain<2> q;
    q.centre = Point<2>(centre[g].x, centre[g].z);
    q.radius = radius[g];
    c.generated_at.push_back(q);
  }
  c.air.u = read_plane_field(f, "/air/velocity");
  c.air.fine_scale = read_plane_field(f, "/air/fine_scale");
  const std::vector<double> p = f.read_doubles("/air/pressure");
  c.air.p = Eigen::Map<const Eigen::VectorXd>(p.data(), Eigen::Index(p.size()));
  c.air.time = f.read_attribute_double("air_time");
  c.air.steps = int(f.read_attribute_int64("air_bdf_steps"));
  if (c.air.steps > 0) c.air.u_old = read_plane_field(f, "/air/previous_velocity");
  c.air.regenerations = int(f.read_attribute_int64("regenerations"));
  c.dt_air = f.read_attribute_double("air_dt");
  c.air_steps = f.read_attribute_int64("air_steps");
  // checkpoints before the cloud check have no seed: -1, the settings' seed
  if (f.has("/air/cloud_seed")) c.air.cloud_seed = f.read_int64("/air/cloud_seed").at(0);
  return c;
}

} // namespace airgrain::meshfree
