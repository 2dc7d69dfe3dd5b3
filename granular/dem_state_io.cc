#include "granular/dem_state_io.h"

#include "core/hdf5_file.h"
#include "granular/contact_network.h"
#include "granular/dem_system.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace airgrain {

namespace {
template <class T> std::vector<T> local(const std::vector<T>& a, std::size_t n) {
  return std::vector<T>(a.begin(), a.begin() + n);
}

// Contact histories under `group`: shear (N x 3), numbers (age, theta, fn, ft, overlap), sliding.
void write_states(Hdf5File& f, const std::string& group, const std::vector<ContactState>& st) {
  std::vector<Vec3> shear(st.size());
  std::vector<double> num(st.size() * 5);
  std::vector<std::int32_t> sliding(st.size());
  for (std::size_t k = 0; k < st.size(); ++k) {
    shear[k] = st[k].shear;
    const double v[5] = {st[k].age, st[k].theta, st[k].fn, st[k].ft(), st[k].overlap};
    std::copy(v, v + 5, num.begin() + 5 * k);
    sliding[k] = st[k].sliding;
  }
  f.write(group + "/shear", shear);
  f.write(group + "/numbers", num);
  f.write(group + "/sliding", sliding);
}

std::vector<ContactState> read_states(const Hdf5File& f, const std::string& group) {
  const auto shear = f.read_vec3(group + "/shear");
  const auto num = f.read_doubles(group + "/numbers");
  const auto sliding = f.read_int32(group + "/sliding");
  std::vector<ContactState> st(shear.size());
  for (std::size_t k = 0; k < st.size(); ++k) {
    st[k].shear = shear[k];
    st[k].age = num[5 * k];
    st[k].theta = num[5 * k + 1];
    st[k].fn = float(num[5 * k + 2]);
    st[k].overlap = float(num[5 * k + 4]);
    st[k].sliding = std::uint8_t(sliding[k]);
  }
  return st;
}
} // namespace

void write_snapshot(Hdf5File& f, const DemSystem& sys, bool with_contacts) {
  const Particles& p = sys.particles;
  const std::size_t n = p.n_local();
  f.write_attribute("time", sys.time);
  f.write_attribute("step", std::int64_t(sys.step_count));
  f.write("/id", local(p.id, n));
  f.write("/position", local(p.x, n));
  f.write("/radius", local(p.radius, n));
  f.write("/velocity", local(p.v, n));
  f.write("/angular_velocity", local(p.omega, n));
  f.write("/force", local(p.f, n));
  if (with_contacts) write_contact_network(contact_network(sys), f);
}

void write_checkpoint_state(Hdf5File& f, const DemSystem& sys) {
  write_snapshot(f, sys, false);
  const Particles& p = sys.particles;
  const std::size_t n = p.n_local();
  f.write("/torque", local(p.torque, n));
  f.write("/mass", local(p.mass, n));
  f.write("/inv_mass", local(p.inv_mass, n));
  f.write("/inv_inertia", local(p.inv_inertia, n));
  const auto recs = sys.contact_records();
  std::vector<std::int64_t> lo(recs.size()), hi(recs.size());
  std::vector<ContactState> states(recs.size());
  for (std::size_t k = 0; k < recs.size(); ++k) {
    lo[k] = recs[k].id_lo;
    hi[k] = recs[k].id_hi;
    states[k] = recs[k].state;
  }
  f.write("/history/id_lo", lo);
  f.write("/history/id_hi", hi);
  write_states(f, "/history", states);
  const auto wall_recs = sys.wall_records();
  std::vector<std::int32_t> wall(wall_recs.size());
  std::vector<std::int64_t> wid(wall_recs.size());
  std::vector<ContactState> wst(wall_recs.size());
  for (std::size_t k = 0; k < wall_recs.size(); ++k) {
    wall[k] = std::int32_t(wall_recs[k].wall);
    wid[k] = wall_recs[k].id;
    wst[k] = wall_recs[k].state;
  }
  f.write("/walls/wall", wall);
  f.write("/walls/id", wid);
  write_states(f, "/walls", wst);
  f.write_attribute("n_walls", std::int64_t(sys.walls.size()));
  // the load of a coupled fluid solver, held between its steps (granular/fluid_load.h)
  if (sys.fluid.active()) {
    f.write("/fluid/force", local(sys.fluid.force, n));
    f.write("/fluid/torque", local(sys.fluid.torque, n));
    f.write("/fluid/drag_k", local(sys.fluid.drag_k, n));
    f.write("/fluid/u_fluid", local(sys.fluid.u_fluid, n));
    f.write("/fluid/drag_impulse", local(sys.fluid.drag_impulse, n));
    if (sys.fluid.added_mass_active()) {
      f.write("/fluid/fluid_velocity_before", local(sys.fluid.fluid_velocity_before, n));
      f.write("/fluid/grain_velocity_before", local(sys.fluid.grain_velocity_before, n));
      f.write("/fluid/added_mass", local(sys.fluid.added_mass, n));
    }
  }
}

void read_checkpoint_state(const Hdf5File& f, DemSystem& sys) {
  Particles p;
  const auto id = f.read_int64("/id");
  const auto x = f.read_vec3("/position");
  const auto r = f.read_doubles("/radius");
  const auto v = f.read_vec3("/velocity");
  const auto w = f.read_vec3("/angular_velocity");
  const auto force = f.read_vec3("/force");
  const auto torque = f.read_vec3("/torque");
  const auto m = f.read_doubles("/mass");
  const auto im = f.read_doubles("/inv_mass");
  const auto ii = f.read_doubles("/inv_inertia");
  for (std::size_t i = 0; i < id.size(); ++i) {
    p.add(id[i], x[i], r[i], 1.0, v[i], w[i]);
    p.f[i] = force[i];
    p.torque[i] = torque[i];
    p.mass[i] = m[i];
    p.inv_mass[i] = im[i];
    p.inv_inertia[i] = ii[i];
  }
  sys.particles = std::move(p);
  sys.time = f.read_attribute_double("time");
  sys.step_count = f.read_attribute_int64("step");
  const auto lo = f.read_int64("/history/id_lo");
  const auto hi = f.read_int64("/history/id_hi");
  const auto states = read_states(f, "/history");
  std::vector<NeighborList::Record> recs(lo.size());
  for (std::size_t k = 0; k < lo.size(); ++k)
    recs[k] = NeighborList::Record{lo[k], hi[k], states[k]};
  sys.set_contact_records(std::move(recs));
  const auto n_walls = f.read_attribute_int64("n_walls");
  if (std::size_t(n_walls) != sys.walls.size())
    throw std::runtime_error("checkpoint has " + std::to_string(n_walls) + " walls, scene has " +
                             std::to_string(sys.walls.size()));
  const auto wall = f.read_int32("/walls/wall");
  const auto wid = f.read_int64("/walls/id");
  const auto wst = read_states(f, "/walls");
  if (wall.size() != wid.size() || wall.size() != wst.size())
    throw std::runtime_error("checkpoint: /walls datasets differ in length");
  std::vector<DemSystem::WallRecord> wall_recs(wall.size());
  for (std::size_t k = 0; k < wall.size(); ++k) {
    if (wall[k] < 0 || std::size_t(wall[k]) >= sys.walls.size())
      throw std::runtime_error("checkpoint: wall index " + std::to_string(wall[k]) +
                               " out of range");
    wall_recs[k] = DemSystem::WallRecord{std::uint32_t(wall[k]), wid[k], wst[k]};
  }
  sys.set_wall_records(std::move(wall_recs));
  sys.fluid.clear();
  if (f.has("/fluid") && f.has("/fluid/force")) {
    FluidLoad& fl = sys.fluid;
    fl.force = f.read_vec3("/fluid/force");
    fl.torque = f.read_vec3("/fluid/torque");
    fl.drag_k = f.read_doubles("/fluid/drag_k");
    fl.u_fluid = f.read_vec3("/fluid/u_fluid");
    fl.drag_impulse = f.read_vec3("/fluid/drag_impulse");
    if (f.has("/fluid/added_mass")) {
      fl.fluid_velocity_before = f.read_vec3("/fluid/fluid_velocity_before");
      fl.grain_velocity_before = f.read_vec3("/fluid/grain_velocity_before");
      fl.added_mass = f.read_vec3("/fluid/added_mass");
    }
    const std::size_t n = id.size();
    const bool am = fl.added_mass_active();
    if (fl.force.size() != n || fl.torque.size() != n || fl.drag_k.size() != n ||
        fl.u_fluid.size() != n || fl.drag_impulse.size() != n ||
        (am && (fl.fluid_velocity_before.size() != n || fl.grain_velocity_before.size() != n ||
                fl.added_mass.size() != n)))
      throw std::runtime_error("checkpoint: /fluid datasets differ in length from /id");
  }
}

} // namespace airgrain
