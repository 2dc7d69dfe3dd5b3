#include "coupled/bed_voids.h"

#include "analysis/image_analysis.h"
#include "coupled/front_view.h"

#include <algorithm>
#include <cmath>

namespace airgrain {

BedVoids measure_bed_voids(const CellScene& scene, const CellParameters& p, double time,
                           double pixels_per_diameter) {
  const double d = p.sizes.diameter;
  // the imaged width: slab length, unrolled sector arc at the mid radius, annulus outer diameter
  double width = p.slab_length;
  if (p.geometry == CellGeometry::sector)
    width = (p.inner_radius + 0.5 * p.gap) * p.sector_angle_deg * M_PI / 180.0;
  else if (p.geometry == CellGeometry::annulus)
    width = 2 * (p.inner_radius + p.gap);
  FrontViewOptions opt;
  opt.width = std::max(64, int(std::lround(width / d * pixels_per_diameter)));
  opt.decorations = false;
  FrontViewFrame frame;
  const Image img = render_front_view(scene, p, time, opt, &frame);
  // gray levels of the picture above the floor (z > 0): the floor row and below are cut off
  const int floor_row = std::clamp(
      int(std::floor(img.height() - (0.0 - frame.z_bottom) / frame.pixel_size)), 1, img.height());
  analysis::GrayImage gray;
  gray.width = img.width();
  gray.height = floor_row;
  gray.v.resize(std::size_t(gray.width) * gray.height);
  for (int y = 0; y < gray.height; ++y)
    for (int x = 0; x < gray.width; ++x) {
      const Rgb& c = img.at(x, y);
      gray.at(x, y) = (float(c.r) + float(c.g) + float(c.b)) / 3.0f;
    }
  analysis::BedImageOptions o;
  o.grains_bright = true;
  const double r_px = 0.5 * pixels_per_diameter;
  o.background_radius = std::max(2, int(std::ceil(2 * r_px)));  // larger than a grain
  o.closing_radius = std::max(1, int(std::lround(0.4 * r_px))); // about half an interstice
  o.pixel_size = frame.pixel_size;
  o.inner_radius = p.inner_radius;
  o.gap = p.gap;
  o.fill_height = p.fill_height;
  o.circumference = frame.width;
  o.tilt_span = frame.width;
  // a void is at least a grain's projected area: smaller openings are interstices
  o.min_void_pixels = std::size_t(std::ceil(M_PI * r_px * r_px));
  const analysis::BedImageAnalysis a = analysis::analyze_bed_image(gray, o);
  BedVoids v;
  v.void_area = a.void_area;
  v.normalized_void_area = a.normalized_void_area;
  v.void_fraction = a.void_fraction;
  v.voids = int(a.void_areas.size());
  return v;
}

} // namespace airgrain
