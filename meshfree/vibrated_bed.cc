#include "meshfree/vibrated_bed.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/chains.h"
#include "analysis/snapshot.h"
#include "granular/contact_network.h"

namespace airgrain::meshfree {

namespace {

VibrationScanRow count_chains(const DemSystem& dem, double t, const Wall& floor,
                              double touch_tolerance) {
  analysis::Snapshot s;
  const Particles& p = dem.particles;
  const std::size_t n = p.n_local();
  VibrationScanRow row;
  row.time = t;
  row.floor_height = floor.offset.z;
  row.floor_velocity = floor.velocity.z;
  for (std::size_t i = 0; i < n; ++i) {
    s.id.push_back(p.id[i]);
    s.position.push_back(p.x[i]);
    s.radius.push_back(p.radius[i]);
    row.mean_velocity_z += p.v[i].z / double(n);
  }
  s.velocity.assign(n, Vec3{});
  s.angular_velocity.assign(n, Vec3{});
  s.force.assign(n, Vec3{});
  s.index_ids();
  s.contacts = contact_network(dem, false);
  s.has_contacts = true;
  row.contacts = s.contacts.contacts.size();
  analysis::ChainCriteria c;
  c.touch_tolerance = touch_tolerance;
  const analysis::Chains ch = analysis::find_chains(s, c);
  row.chains = ch.members.size();
  row.largest = ch.members.empty() ? 0 : ch.members[0].size();
  for (const auto& m : ch.members)
    if (m.size() >= 2 && m.size() <= 20) ++row.small_chains;
  return row;
}

} // namespace

VibratedBed vibrate_bed(DemSystem& dem, std::size_t floor_wall, const BedVibration& v,
                        double gravity) {
  if (!(v.gamma >= 0) || !(v.frequency > 0) || !(v.cycles > 0) || !(v.scan_interval > 0))
    throw std::invalid_argument("vibrate_bed: need Gamma >= 0, frequency > 0, cycles > 0 and a "
                                "scan interval > 0");
  if (floor_wall >= dem.walls.size())
    throw std::invalid_argument("vibrate_bed: no such floor wall");
  VibratedBed out;
  const double omega = 2 * M_PI * v.frequency;
  out.amplitude = v.gamma * gravity / (omega * omega); // Gamma = A omega^2 / g
  const double t0 = dem.time;
  Wall& floor = dem.walls[floor_wall];
  // z_f = z_0 + A - A cos(omega (t - t0)) = z_0 + A + A sin(omega t - omega t0 - pi/2)
  floor.point.z += out.amplitude;
  floor.motion_direction = {0, 0, 1};
  floor.motion = TimeFunction::sinusoidal(out.amplitude, omega, -omega * t0 - 0.5 * M_PI);
  floor.update(dem.time); // offset -A: the floor starts at z_0
  dem.setup(true);
  const double duration = v.cycles / v.frequency;
  const std::int64_t steps = std::max<std::int64_t>(1, std::llround(duration / dem.settings.dt));
  const std::int64_t per_scan =
      std::max<std::int64_t>(1, std::llround(v.scan_interval / v.frequency / dem.settings.dt));
  auto scan = [&]() {
    VibrationScanRow r = count_chains(dem, dem.time - t0, floor, v.touch_tolerance);
    r.floor_height += out.amplitude; // offset is -A ... +A about z_0 + A
    out.scan.push_back(r);
  };
  scan();
  for (std::int64_t done = 0; done < steps;) {
    const std::int64_t k = std::min(per_scan, steps - done);
    dem.run(k);
    done += k;
    scan();
  }
  return out;
}

} // namespace airgrain::meshfree
