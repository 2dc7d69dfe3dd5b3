// The void measurement of airgrain-cell's series.csv (coupled/bed_voids.h): a bed of known
// geometry, a close-packed layer of grains in the front plane of the slab with holes cut out, is
// rendered and analysed; the measured void area is compared with the area of the holes.
#include "coupled/bed_voids.h"
#include "tests/measured.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace airgrain;

namespace {

struct Hole {
  double x, z, radius;
};

// A hexagonal layer of grains of diameter d in the front plane of the slab up to the fill height,
// without the grains whose disc reaches into one of the hole discs.
// `removed` counts the grains left out: each vacates its Voronoi hexagon, (sqrt 3 / 2) d^2.
CellScene layer_with_holes(CellParameters& p, const std::vector<Hole>& holes,
                           int* removed = nullptr) {
  p.geometry = CellGeometry::slab;
  p.slab_length = 0.012;
  p.fill_height = 0.008;
  p.outer_height = p.inner_height = 0.02;
  CellScene sc = make_cell_scene(p);
  const double d = p.sizes.diameter, r = 0.5 * d;
  std::int64_t id = 0;
  const double dz = d * std::sqrt(3.0) / 2;
  for (int row = 0; r + row * dz <= p.fill_height - r; ++row) {
    const double z = r + row * dz;
    for (double x = (row % 2 ? d : r); x < p.slab_length; x += d) {
      bool inside = false;
      for (const Hole& h : holes) inside = inside || std::hypot(x - h.x, z - h.z) < h.radius + r;
      if (!inside)
        sc.system->particles.add(id++, {x, 0.5 * p.gap, z}, r, 2500);
      else if (removed)
        ++*removed;
    }
  }
  return sc;
}

} // namespace

TEST(BedVoids, DenseLayerHasNoVoid) {
  CellParameters p;
  const CellScene sc = layer_with_holes(p, {});
  const BedVoids v = measure_bed_voids(sc, p, 0.0, 6);
  airgrain::testing::report_measured("dense layer void area / grain area",
                                     v.void_area / (M_PI * 0.25 * 330e-6 * 330e-6), 0, 0.5,
                                     "no void: interstices smaller than a grain are bed");
  EXPECT_EQ(v.voids, 0);
  EXPECT_LT(v.void_area, 0.5 * M_PI * 0.25 * p.sizes.diameter * p.sizes.diameter);
}

TEST(BedVoids, HolesOfKnownAreaAreMeasured) {
  CellParameters p;
  const double d = p.sizes.diameter;
  // two holes, 3 d and 5 d in radius, well inside the bed
  const std::vector<Hole> holes{{0.003, 0.003, 3 * d}, {0.008, 0.004, 5 * d}};
  int removed = 0;
  const CellScene sc = layer_with_holes(p, holes, &removed);
  // The space the removed grains vacate: their Voronoi hexagons. The image sees the region no
  // remaining grain covers: the hexagons plus the scallops between neighbouring rim grains (two
  // touching discs of radius r leave r^2 (2 - pi/2) = 0.43 r^2 under their common tangent, a mean
  // depth of 0.107 d), which the closing of the grain mask partly fills. So the void area lies
  // between the hexagons (minus a pixel row along the rim) and the hexagons plus rim x 0.107 d.
  const double vacated = removed * std::sqrt(3.0) / 2 * d * d;
  double perimeter = 0;
  for (const Hole& h : holes) perimeter += 2 * M_PI * (h.radius + 0.5 * d);
  const double scallops = perimeter * (2 - M_PI / 2) / 4 * d;
  for (double ppd : {6.0, 10.0}) {
    const BedVoids v = measure_bed_voids(sc, p, 0.0, ppd);
    EXPECT_EQ(v.voids, 2) << ppd << " pixels per diameter";
    const double pixel_row = perimeter * d / ppd;
    airgrain::testing::report_measured(
        "void area / (vacated hexagons + half the rim scallops) at " + std::to_string(int(ppd)) +
            " px per d",
        v.void_area / (vacated + 0.5 * scallops), 1.0, (0.5 * scallops + pixel_row) / vacated,
        "rim scallops 0.107 d deep, partly closed; one pixel row");
    EXPECT_GT(v.void_area, vacated - pixel_row);
    EXPECT_LT(v.void_area, vacated + scallops + pixel_row);
    // S* = S / (H0 C), C the imaged slab length
    EXPECT_NEAR(v.normalized_void_area, v.void_area / (p.fill_height * p.slab_length),
                1e-12 * v.normalized_void_area);
  }
}

TEST(BedVoids, OpenDentInTheSurfaceIsNotAVoid) {
  // a hole cut through the free surface connects to the air above: not a bubble
  CellParameters p;
  const double d = p.sizes.diameter;
  const CellScene sc = layer_with_holes(p, {{0.006, 0.008, 6 * d}});
  const BedVoids v = measure_bed_voids(sc, p, 0.0, 6);
  EXPECT_EQ(v.voids, 0);
}
