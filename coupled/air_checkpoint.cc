#include "coupled/air_checkpoint.h"

#include "core/hdf5_file.h"
#include "core/input_error.h"

#include <cmath>
#include <cstdio>

namespace airgrain {

namespace {

const char* const component_name[3] = {"u0", "u1", "u2"};

void write_faces(Hdf5File& f, const std::string& group, const FaceFields& v) {
  for (int c = 0; c < 3; ++c) f.write(group + "/" + component_name[c], v.c[c]);
}

void read_faces(const Hdf5File& f, const std::string& group, FaceFields& v) {
  for (int c = 0; c < 3; ++c) v.c[c] = f.read_doubles(group + "/" + component_name[c]);
}

std::vector<double> as_vector(const Vec3& v) {
  return {v.x, v.y, v.z};
}
Vec3 as_vec3(const std::vector<double>& v) {
  return v.size() == 3 ? Vec3{v[0], v[1], v[2]} : Vec3{};
}

// The grid, cells and spacing per direction, as stored (so a restart on another grid is refused).
std::vector<double> grid_signature(const AirGrid& g) {
  std::vector<double> s;
  for (int d = 0; d < 3; ++d) {
    s.push_back(g.n[d]);
    s.push_back(g.h[d]);
    s.push_back(g.origin[d]);
  }
  return s;
}

} // namespace

void write_air_checkpoint(Hdf5File& f, const AirCoupling& coupling) {
  const AirSolverState s = coupling.air().state();
  f.write("/air/grid", grid_signature(coupling.air().grid()));
  write_faces(f, "/air/velocity", s.u);
  write_faces(f, "/air/velocity_old", s.u_old);
  write_faces(f, "/air/air_fraction_faces", s.phi_face);
  write_faces(f, "/air/last_drag", s.last_drag);
  f.write("/air/pressure", s.p);
  f.write("/air/air_fraction", s.phi_cell);
  f.write("/air/air_fraction_now", s.phi_cell_now);
  f.write("/air/air_fraction_old", s.phi_cell_old);
  f.write("/air/step", std::vector<double>{s.dt, double(s.steps)});
  // the conservative d(phi u)/dt history and the BDF2 momentum ledger (issue #4, air side)
  write_faces(f, "/air/air_fraction_faces_now", s.phi_face_now);
  write_faces(f, "/air/air_fraction_faces_old", s.phi_face_old);
  std::vector<double> ledger = as_vector(s.momentum_now);
  for (const Vec3& v : {s.momentum_old, s.momentum_ledger})
    for (int c = 0; c < 3; ++c) ledger.push_back(v[c]);
  ledger.push_back(s.ledger_started ? 1.0 : 0.0);
  f.write("/air/momentum_ledger", ledger);
  const AirCouplingTotals& t = coupling.totals();
  f.write("/air/totals/to_air", as_vector(t.to_air));
  f.write("/air/totals/to_grains", as_vector(t.to_grains));
  f.write("/air/totals/pending", as_vector(t.pending));
}

bool has_air_checkpoint(const Hdf5File& f) {
  return f.has("/air") && f.has("/air/grid");
}

void read_air_checkpoint(const Hdf5File& f, const std::string& checkpoint, DemSystem& dem,
                         AirCoupling& coupling) {
  if (!has_air_checkpoint(f))
    throw InputError(checkpoint, "/air", "(absent)",
                     "a checkpoint of a run with the effect air (this one was written without "
                     "air: restart it without the effect air)");
  const std::vector<double> stored = f.read_doubles("/air/grid");
  const std::vector<double> now = grid_signature(coupling.air().grid());
  bool same = stored.size() == now.size();
  for (std::size_t k = 0; same && k < now.size(); ++k)
    same = std::abs(stored[k] - now[k]) <= 1e-12 * std::max(1.0, std::abs(now[k]));
  if (!same) {
    char text[160];
    std::snprintf(text, sizeof text, "%g x %g x %g cells", stored.size() == 9 ? stored[0] : 0.0,
                  stored.size() == 9 ? stored[3] : 0.0, stored.size() == 9 ? stored[6] : 0.0);
    throw InputError(checkpoint, "/air/grid", text,
                     "the air grid of the run's parameters (Air/cell size and the cell size must "
                     "not change across a restart)");
  }
  AirSolverState s;
  read_faces(f, "/air/velocity", s.u);
  read_faces(f, "/air/velocity_old", s.u_old);
  read_faces(f, "/air/air_fraction_faces", s.phi_face);
  read_faces(f, "/air/last_drag", s.last_drag);
  s.p = f.read_doubles("/air/pressure");
  s.phi_cell = f.read_doubles("/air/air_fraction");
  s.phi_cell_now = f.read_doubles("/air/air_fraction_now");
  s.phi_cell_old = f.read_doubles("/air/air_fraction_old");
  const std::vector<double> step = f.read_doubles("/air/step");
  if (step.size() != 2) throw InputError(checkpoint, "/air/step", "?", "two values (dt, steps)");
  s.dt = step[0];
  s.steps = int(step[1]);
  if (f.has("/air/air_fraction_faces_old")) { // absent in checkpoints before the flux form
    read_faces(f, "/air/air_fraction_faces_now", s.phi_face_now);
    read_faces(f, "/air/air_fraction_faces_old", s.phi_face_old);
    const std::vector<double> l = f.read_doubles("/air/momentum_ledger");
    if (l.size() != 10)
      throw InputError(checkpoint, "/air/momentum_ledger", std::to_string(l.size()) + " values",
                       "10 values (momentum now, before, ledger, started)");
    s.momentum_now = {l[0], l[1], l[2]};
    s.momentum_old = {l[3], l[4], l[5]};
    s.momentum_ledger = {l[6], l[7], l[8]};
    s.ledger_started = l[9] != 0;
  }
  AirCouplingTotals t;
  t.to_air = as_vec3(f.read_doubles("/air/totals/to_air"));
  t.to_grains = as_vec3(f.read_doubles("/air/totals/to_grains"));
  t.pending = as_vec3(f.read_doubles("/air/totals/pending"));
  coupling.resume(dem, s, t);
}

} // namespace airgrain
