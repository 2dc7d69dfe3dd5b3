#include "vms_chain/march_checkpoint.h"

#include <cstdint>
#include <stdexcept>

#include "core/hdf5_file.h"

namespace airgrain::chain {

namespace {

constexpr std::int64_t format_version = 1;

void put(Hdf5File& f, const std::string& name, const std::vector<double>& v) {
  if (!v.empty()) f.write(name, v);
}
std::vector<double> get(const Hdf5File& f, const std::string& name) {
  return f.has(name) ? f.read_doubles(name) : std::vector<double>{};
}

template <class T>
std::vector<double> flat(const std::vector<std::vector<T>>& rows, std::size_t width) {
  std::vector<double> v;
  for (const auto& r : rows) {
    if (r.size() != width) throw std::invalid_argument("march checkpoint: ragged series");
    v.insert(v.end(), r.begin(), r.end());
  }
  return v;
}
template <class T>
std::vector<std::vector<T>> unflat(const std::vector<double>& v, std::size_t rows,
                                   std::size_t width, const std::string& name) {
  if (v.size() != rows * width)
    throw std::runtime_error("march checkpoint: " + name + " has " + std::to_string(v.size()) +
                             " values, expected " + std::to_string(rows * width));
  std::vector<std::vector<T>> out(rows);
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < width; ++j) out[i].push_back(T(v[i * width + j]));
  return out;
}

} // namespace

void write_march_checkpoint(const std::string& path, const Chain3dMarchState& st) {
  Hdf5File f(path, Hdf5File::Mode::create);
  const Chain3dMarchResult& r = st.so_far;
  const std::size_t n_out = r.time.size();
  const std::size_t nb = n_out ? r.centre_rotation.front().size() : 0;
  const std::size_t nc = st.overlap.size();
  f.write_attribute("format", std::string("airgrain-chain 3D lifetime march checkpoint"));
  f.write_attribute("format_version", format_version);
  f.write_attribute("step", std::int64_t(st.step));
  f.write_attribute("stop_time", st.stop_time);
  f.write_attribute("n_dofs", std::int64_t(st.n_dofs));
  f.write_attribute("n_pairs", std::int64_t(st.n_pairs));
  f.write_attribute("prestress_norm", st.prestress_norm);
  f.write_attribute("time_step", st.time_step);
  f.write_attribute("newmark_gamma", st.newmark_gamma);
  f.write_attribute("output_interval", st.output_interval);
  f.write_attribute("contacts", std::int64_t(st.contacts));
  f.write_attribute("kinematics", std::int64_t(st.kinematics));
  f.write_attribute("geometric_stiffness", std::int64_t(st.geometric_stiffness));
  f.write_attribute("n_outputs", std::int64_t(n_out));
  f.write_attribute("n_beads", std::int64_t(nb));
  f.write_attribute("n_contacts", std::int64_t(nc));
  put(f, "state/w", st.w);
  put(f, "state/v", st.v);
  put(f, "state/a", st.a);
  if (!st.pair_state.empty())
    f.write("state/pair_state",
            std::vector<std::int32_t>(st.pair_state.begin(), st.pair_state.end()));
  put(f, "state/slip_force", st.slip_force);
  put(f, "state/rel_y", st.rel_y);
  put(f, "state/rel_z", st.rel_z);
  put(f, "state/overlap", st.overlap);
  put(f, "state/amplitude", st.amplitude);
  // the result so far
  put(f, "result/time", r.time);
  std::vector<double> cd;
  for (const auto& row : r.centre_displacement) {
    if (row.size() != nb) throw std::invalid_argument("march checkpoint: ragged series");
    for (const auto& c : row) cd.insert(cd.end(), {c[0], c[1]});
  }
  put(f, "result/centre_displacement", cd);
  put(f, "result/centre_rotation", flat(r.centre_rotation, nb));
  put(f, "result/overlap", flat(r.overlap, nc));
  put(f, "result/normal_force", flat(r.normal_force, nc));
  put(f, "result/tangential_force", flat(r.tangential_force, nc));
  put(f, "result/rolling_moment", flat(r.rolling_moment, nc));
  put(f, "result/active_pairs", flat(r.active_pairs, nc));
  put(f, "result/slip_pairs", flat(r.slip_pairs, nc));
  const std::pair<const char*, double> figures[] = {
      {"separation_time", r.separation_time},
      {"separation_contact", r.separation_contact},
      {"contact_iterations", double(r.contact_iterations)},
      {"unconverged_steps", r.unconverged_steps},
      {"cut_steps", r.cut_steps},
      {"smallest_time_step", r.smallest_time_step},
      {"amg_rebuilds", r.amg_rebuilds},
      {"breached", r.breached},
      {"chain_lifetime", r.chain_lifetime},
      {"breach_contact", r.breach_contact},
      {"yielded", r.yielded},
      {"yield_time", r.yield_time},
      {"yield_contact", r.yield_contact},
      {"max_friction_ratio", r.max_friction_ratio},
      {"max_gap_correction_over_overlap", r.max_gap_correction_over_overlap},
      {"max_normal_force_over_prestress", r.max_normal_force_over_prestress},
      {"max_tension_fraction", r.max_tension_fraction},
      {"max_rolling_moment_ratio", r.max_rolling_moment_ratio},
      {"liftoff_time", r.liftoff_time},
      {"liftoff_contact", r.liftoff_contact},
      {"steps", r.steps},
      {"cg_iterations", double(r.cg_iterations)},
      {"resumed_from", r.resumed_from},
      {"wall_seconds", r.wall_seconds}};
  for (const auto& [name, value] : figures) f.write_attribute(std::string("result_") + name, value);
  f.flush();
}

Chain3dMarchState read_march_checkpoint(const std::string& path) {
  const Hdf5File f(path, Hdf5File::Mode::read);
  if (f.read_attribute_string("format") != "airgrain-chain 3D lifetime march checkpoint")
    throw std::runtime_error("not a 3D lifetime march checkpoint");
  if (f.read_attribute_int64("format_version") != format_version)
    throw std::runtime_error("march checkpoint format version " +
                             std::to_string(f.read_attribute_int64("format_version")) +
                             ", this build reads " + std::to_string(format_version));
  Chain3dMarchState st;
  st.step = unsigned(f.read_attribute_int64("step"));
  st.stop_time = f.read_attribute_double("stop_time");
  st.n_dofs = std::size_t(f.read_attribute_int64("n_dofs"));
  st.n_pairs = std::size_t(f.read_attribute_int64("n_pairs"));
  st.prestress_norm = f.read_attribute_double("prestress_norm");
  st.time_step = f.read_attribute_double("time_step");
  st.newmark_gamma = f.read_attribute_double("newmark_gamma");
  st.output_interval = f.read_attribute_double("output_interval");
  st.contacts = int(f.read_attribute_int64("contacts"));
  // written since the finite-rotation kinematics; the checkpoints before are linear
  st.kinematics = f.has_attribute("kinematics") ? int(f.read_attribute_int64("kinematics")) : 0;
  st.geometric_stiffness = f.read_attribute_int64("geometric_stiffness") != 0;
  const auto n_out = std::size_t(f.read_attribute_int64("n_outputs"));
  const auto nb = std::size_t(f.read_attribute_int64("n_beads"));
  const auto nc = std::size_t(f.read_attribute_int64("n_contacts"));
  st.w = get(f, "state/w");
  st.v = get(f, "state/v");
  st.a = get(f, "state/a");
  if (f.has("state/pair_state")) {
    const auto ps = f.read_int32("state/pair_state");
    st.pair_state.assign(ps.begin(), ps.end());
  }
  st.slip_force = get(f, "state/slip_force");
  st.rel_y = get(f, "state/rel_y");
  st.rel_z = get(f, "state/rel_z");
  st.overlap = get(f, "state/overlap");
  st.amplitude = get(f, "state/amplitude");
  if (st.overlap.size() != nc) throw std::runtime_error("march checkpoint: overlap size");
  Chain3dMarchResult& r = st.so_far;
  r.time = get(f, "result/time");
  if (r.time.size() != n_out) throw std::runtime_error("march checkpoint: result/time size");
  for (const auto& row : unflat<double>(get(f, "result/centre_displacement"), n_out, 2 * nb,
                                        "result/centre_displacement")) {
    std::vector<std::array<double, 2>> c(nb);
    for (std::size_t k = 0; k < nb; ++k) c[k] = {row[2 * k], row[2 * k + 1]};
    r.centre_displacement.push_back(c);
  }
  r.centre_rotation =
      unflat<double>(get(f, "result/centre_rotation"), n_out, nb, "result/centre_rotation");
  r.overlap = unflat<double>(get(f, "result/overlap"), n_out, nc, "result/overlap");
  r.normal_force = unflat<double>(get(f, "result/normal_force"), n_out, nc, "result/normal_force");
  r.tangential_force =
      unflat<double>(get(f, "result/tangential_force"), n_out, nc, "result/tangential_force");
  r.rolling_moment =
      unflat<double>(get(f, "result/rolling_moment"), n_out, nc, "result/rolling_moment");
  r.active_pairs =
      unflat<unsigned>(get(f, "result/active_pairs"), n_out, nc, "result/active_pairs");
  r.slip_pairs = unflat<unsigned>(get(f, "result/slip_pairs"), n_out, nc, "result/slip_pairs");
  const auto fig = [&](const char* name) {
    return f.read_attribute_double(std::string("result_") + name);
  };
  r.separation_time = fig("separation_time");
  r.separation_contact = int(fig("separation_contact"));
  r.contact_iterations = static_cast<unsigned long>(fig("contact_iterations"));
  r.unconverged_steps = unsigned(fig("unconverged_steps"));
  r.amg_rebuilds = unsigned(fig("amg_rebuilds"));
  r.breached = fig("breached") != 0;
  r.chain_lifetime = fig("chain_lifetime");
  r.breach_contact = int(fig("breach_contact"));
  r.yielded = fig("yielded") != 0;
  r.yield_time = fig("yield_time");
  r.yield_contact = int(fig("yield_contact"));
  r.max_friction_ratio = fig("max_friction_ratio");
  // written since the finite-rotation kinematics (0 in the checkpoints before)
  const auto fig_or_0 = [&](const char* name) {
    return f.has_attribute(std::string("result_") + name) ? fig(name) : 0.0;
  };
  r.max_gap_correction_over_overlap = fig_or_0("max_gap_correction_over_overlap");
  // written since the cutback (0 in the checkpoints before)
  r.cut_steps = unsigned(fig_or_0("cut_steps"));
  r.smallest_time_step = fig_or_0("smallest_time_step");
  r.max_normal_force_over_prestress = fig_or_0("max_normal_force_over_prestress");
  r.max_tension_fraction = fig("max_tension_fraction");
  r.max_rolling_moment_ratio = fig("max_rolling_moment_ratio");
  r.liftoff_time = fig("liftoff_time");
  r.liftoff_contact = int(fig("liftoff_contact"));
  r.steps = unsigned(fig("steps"));
  r.cg_iterations = static_cast<unsigned long>(fig("cg_iterations"));
  r.resumed_from = unsigned(fig("resumed_from"));
  r.wall_seconds = fig("wall_seconds");
  return st;
}

} // namespace airgrain::chain
