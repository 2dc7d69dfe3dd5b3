#include "analysis/snapshot.h"

#include <cmath>
#include <fstream>

#include "core/hdf5_file.h"
#include "core/input_error.h"

namespace airgrain::analysis {

void Snapshot::index_ids() {
  row.clear();
  row.reserve(id.size());
  for (std::size_t i = 0; i < id.size(); ++i)
    if (!row.emplace(id[i], i).second)
      throw InputError(path, "/id", std::to_string(id[i]), "each grain id once");
}

std::vector<double> Snapshot::masses(double density) const {
  if (!mass.empty()) return mass;
  std::vector<double> m(radius.size());
  for (std::size_t i = 0; i < radius.size(); ++i)
    m[i] = density * 4.0 / 3.0 * M_PI * radius[i] * radius[i] * radius[i];
  return m;
}

namespace {
void require(const Hdf5File& f, const std::string& path, const std::string& name) {
  if (!f.has(name)) throw InputError(path, name, "missing", "a snapshot with dataset " + name);
}

void require_rows(const std::string& path, const std::string& name, std::size_t got,
                  std::size_t want) {
  if (got != want)
    throw InputError(path, name, std::to_string(got) + " rows",
                     std::to_string(want) + " rows (one per entry of the matching dataset)");
}
} // namespace

Snapshot read_snapshot(const std::string& path, bool need_contacts) {
  {
    std::ifstream probe(path);
    if (!probe) throw InputError(path, "", "missing or unreadable", "a readable HDF5 snapshot");
  }
  Snapshot s;
  s.path = path;
  try {
    const Hdf5File f(path, Hdf5File::Mode::read);
    require(f, path, "/id");
    require(f, path, "/position");
    require(f, path, "/radius");
    require(f, path, "/velocity");
    s.id = f.read_int64("/id");
    s.position = f.read_vec3("/position");
    s.radius = f.read_doubles("/radius");
    s.velocity = f.read_vec3("/velocity");
    const std::size_t n = s.id.size();
    require_rows(path, "/position", s.position.size(), n);
    require_rows(path, "/radius", s.radius.size(), n);
    require_rows(path, "/velocity", s.velocity.size(), n);
    if (f.has("/angular_velocity")) {
      s.angular_velocity = f.read_vec3("/angular_velocity");
      require_rows(path, "/angular_velocity", s.angular_velocity.size(), n);
    }
    if (f.has("/force")) {
      s.force = f.read_vec3("/force");
      require_rows(path, "/force", s.force.size(), n);
    }
    if (f.has("/mass")) {
      s.mass = f.read_doubles("/mass");
      require_rows(path, "/mass", s.mass.size(), n);
    }
    try {
      s.time = f.read_attribute_double("time");
    } catch (const std::exception&) {
      throw InputError(path, "time", "missing", "a snapshot with a double attribute 'time'");
    }
    s.index_ids();
    s.has_contacts = f.has("/contacts/id_i");
    if (!s.has_contacts && need_contacts)
      throw InputError(path, "/contacts/id_i", "missing", "a snapshot with its contact network");
    if (s.has_contacts) {
      static const char* names[] = {"/contacts/id_i",   "/contacts/id_j",    "/contacts/normal",
                                    "/contacts/branch", "/contacts/overlap", "/contacts/fn",
                                    "/contacts/ft",     "/contacts/sliding", "/contacts/age"};
      for (const char* d : names) require(f, path, d);
      const auto a = f.read_int64("/contacts/id_i");
      const auto b = f.read_int64("/contacts/id_j");
      const auto nrm = f.read_vec3("/contacts/normal");
      const auto br = f.read_vec3("/contacts/branch");
      const auto ov = f.read_doubles("/contacts/overlap");
      const auto fn = f.read_doubles("/contacts/fn");
      const auto ft = f.read_doubles("/contacts/ft");
      const auto sl = f.read_int32("/contacts/sliding");
      const auto age = f.read_doubles("/contacts/age");
      const std::size_t m = a.size();
      require_rows(path, "/contacts/id_j", b.size(), m);
      require_rows(path, "/contacts/normal", nrm.size(), m);
      require_rows(path, "/contacts/branch", br.size(), m);
      require_rows(path, "/contacts/overlap", ov.size(), m);
      require_rows(path, "/contacts/fn", fn.size(), m);
      require_rows(path, "/contacts/ft", ft.size(), m);
      require_rows(path, "/contacts/sliding", sl.size(), m);
      require_rows(path, "/contacts/age", age.size(), m);
      // the tangential force vector (newer snapshots); older ones carry only its magnitude
      const bool has_tf = f.has("/contacts/tangential_force");
      const auto tf = has_tf ? f.read_vec3("/contacts/tangential_force") : std::vector<Vec3>();
      if (has_tf) require_rows(path, "/contacts/tangential_force", tf.size(), m);
      s.contacts.time = s.time;
      s.contacts.contacts.resize(m);
      for (std::size_t k = 0; k < m; ++k) {
        if (!s.row.count(a[k]))
          throw InputError(path, "/contacts/id_i", std::to_string(a[k]), "ids listed in /id");
        if (b[k] >= 0 && !s.row.count(b[k]))
          throw InputError(path, "/contacts/id_j", std::to_string(b[k]),
                           "ids listed in /id, or -1 - w for wall w");
        s.contacts.contacts[k] =
            Contact{a[k], b[k],  nrm[k], br[k], ov[k], fn[k], ft[k],
                    has_tf ? tf[k] : Vec3{}, sl[k] != 0, age[k]};
      }
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, "", "unreadable (" + std::string(e.what()) + ")",
                     "an HDF5 snapshot as written by the simulators");
  }
  return s;
}

void write_snapshot(const Snapshot& s, const std::string& path) {
  Hdf5File f(path, Hdf5File::Mode::create);
  f.write_attribute("time", s.time);
  f.write("/id", s.id);
  f.write("/position", s.position);
  f.write("/radius", s.radius);
  f.write("/velocity", s.velocity);
  f.write("/angular_velocity",
          s.angular_velocity.empty() ? std::vector<Vec3>(s.id.size()) : s.angular_velocity);
  f.write("/force", s.force.empty() ? std::vector<Vec3>(s.id.size()) : s.force);
  if (!s.mass.empty()) f.write("/mass", s.mass);
  if (s.has_contacts) {
    const auto& c = s.contacts.contacts;
    std::vector<std::int64_t> a, b;
    std::vector<Vec3> nrm, br;
    std::vector<double> ov, fn, ft, age;
    std::vector<std::int32_t> sl;
    for (const Contact& k : c) {
      a.push_back(k.id_i);
      b.push_back(k.id_j);
      nrm.push_back(k.normal);
      br.push_back(k.branch);
      ov.push_back(k.overlap);
      fn.push_back(k.fn);
      ft.push_back(k.ft);
      sl.push_back(k.sliding ? 1 : 0);
      age.push_back(k.age);
    }
    f.write_attribute("contacts_time", s.time);
    f.write("/contacts/id_i", a);
    f.write("/contacts/id_j", b);
    f.write("/contacts/normal", nrm);
    f.write("/contacts/branch", br);
    f.write("/contacts/overlap", ov);
    f.write("/contacts/fn", fn);
    f.write("/contacts/ft", ft);
    f.write("/contacts/sliding", sl);
    f.write("/contacts/age", age);
  }
  f.flush();
}

} // namespace airgrain::analysis
