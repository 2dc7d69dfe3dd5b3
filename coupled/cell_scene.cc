#include "coupled/cell_scene.h"

#include "core/input_error.h"
#include "granular/dump_io.h"

#include <cmath>
#include <sstream>

namespace airgrain {

CellScene make_cell_scene(const CellParameters& p) {
  CellScene sc;
  DemSettings s = p.dem_settings();
  // Vibration: z(t) = A sin(w t) or a parsed expression.
  TimeFunction motion = TimeFunction::none();
  if (p.has_effect("vibration")) {
    if (!p.motion_expression.empty())
      motion = TimeFunction::expression(p.motion_expression, "", p.source_file,
                                        "Vibration/motion expression");
    else if (p.amplitude > 0)
      motion = TimeFunction::sinusoidal(p.amplitude, p.angular_frequency());
  }
  sc.cell_motion = motion;
  if (p.vibration_method == VibrationMethod::cell_frame) s.frame_motion = motion;
  s.grain_contacts = p.has_effect("grain contacts");
  sc.system = std::make_unique<DemSystem>(s);
  DemSystem& sys = *sc.system;
  const double R0 = p.inner_radius, R1 = p.inner_radius + p.gap;
  const double d = p.sizes.max_diameter();
  if (p.has_effect("walls")) {
    sys.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}));
    sc.floor_wall = 0;
    if (p.geometry == CellGeometry::slab) {
      sys.walls.push_back(Wall::plane("inner wall (y = 0)", {0, 0, 0}, {0, 1, 0}));
      sys.walls.push_back(Wall::plane("outer wall (y = t)", {0, p.gap, 0}, {0, -1, 0}));
    } else {
      sys.walls.push_back(Wall::cylinder("inner cylinder", R0, false, 0.0, p.inner_height));
      sys.walls.push_back(Wall::cylinder("outer cylinder", R1, true, 0.0, p.outer_height));
    }
    if (p.vibration_method == VibrationMethod::moving_walls)
      for (Wall& w : sys.walls) {
        w.motion_direction = {0, 0, 1};
        w.motion = motion;
      }
  }
  if (p.geometry == CellGeometry::slab) {
    sys.periodic.periodic[0] = true;
    sys.periodic.lo = {0, 0, 0};
    sys.periodic.hi = {p.slab_length, p.gap, p.inner_height};
    sc.radial = false;
    sc.r_min = -d;
    sc.r_max = p.gap + d;
  } else {
    if (p.geometry == CellGeometry::sector) {
      sys.periodic.rotational = true;
      sys.periodic.sector_angle = p.sector_angle_deg * M_PI / 180.0;
    }
    sc.r_min = R0 - d;
    sc.r_max = R1 + d;
  }
  sc.z_min = -d - (p.vibration_method == VibrationMethod::moving_walls ? p.amplitude : 0.0);
  sc.z_max = 1.0;
  return sc;
}

void add_cell_grains(CellScene& sc, const CellParameters& p) {
  DemSystem& sys = *sc.system;
  if (!p.import_dump.empty()) {
    const DumpFrame fr = read_dump(p.import_dump);
    for (const DumpGrain& g : fr.grains)
      sys.particles.add(g.id, g.x, g.radius, g.density > 0 ? g.density : p.grain_material.density,
                        g.v, g.omega);
    sc.fill.n_grains = fr.grains.size();
    return;
  }
  FillRegion region;
  region.lo = {0, 0, 0};
  region.hi = {p.slab_length, p.gap, p.fill_height};
  if (p.geometry == CellGeometry::slab) {
    region.shape = FillRegion::Shape::box;
  } else {
    region.shape =
        p.geometry == CellGeometry::sector ? FillRegion::Shape::sector : FillRegion::Shape::annulus;
    region.r_inner = p.inner_radius;
    region.r_outer = p.inner_radius + p.gap;
    region.sector_angle = p.sector_angle_deg * M_PI / 180.0;
    if (region.shape == FillRegion::Shape::sector) {
      region.lo.x = region.lo.y = -region.r_outer;
      region.hi.x = region.hi.y = region.r_outer;
    }
  }
  try {
    sc.fill = fill_region(sys, region, p.sizes, p.solid_fraction, p.seed);
  } catch (const std::invalid_argument& e) {
    throw InputError(p.origin("Cell/solid fraction"), "Cell/solid fraction",
                     std::to_string(p.solid_fraction),
                     std::string("a fill the cell can hold: ") + e.what());
  }
}

double cell_frame_z(const CellScene& sc, double z, double /*t*/) {
  // Height above the floor: in the cell frame the floor is at rest (offset 0); with moving walls
  // (or while they are held still for settling) its current offset is subtracted.
  const DemSystem& sys = *sc.system;
  if (sc.floor_wall < 0) return z;
  return z - sys.walls[sc.floor_wall].offset.z;
}

std::string CellScene::describe() const {
  std::ostringstream os;
  os << system->particles.n_local() << " grains, " << system->walls.size() << " walls";
  if (system->periodic.any()) os << ", periodic";
  return os.str();
}

} // namespace airgrain
