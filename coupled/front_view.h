#pragma once
// A front view of the cell as in the paper's photographs: grains seen through the outer wall,
// light beads on the dark painted inner cylinder, nearer grains drawn over farther ones.
//  - annulus: projection on the (x, z) plane of the front half (y < 0), seen from y = -infinity;
//  - sector: the unrolled sector (arc length at the mid radius, z), seen from outside;
//  - slab: the (x, z) plane seen from the outer wall y = t.
#include <string>

#include "core/image.h"
#include "coupled/cell_scene.h"

namespace airgrain {

struct FrontViewOptions {
  int width = 1000;
  double z_top = 0; // top of the picture in the cell frame [m]; 0: twice the fill height
  std::string label;
  bool decorations = true; // the floor, the top of the outer cylinder and the label
};

// Where the picture lies in the cell: metres per pixel, the horizontal extent (arc length at the
// mid radius for the sector, the slab length, the outer diameter for the annulus) and the
// cell-frame height of the picture's bottom edge.
struct FrontViewFrame {
  double pixel_size = 0; // m per pixel
  double width = 0;      // m
  double z_bottom = 0;   // m
};

Image render_front_view(const CellScene& scene, const CellParameters& p, double time,
                        const FrontViewOptions& opt, FrontViewFrame* frame = nullptr);
void write_front_view(const CellScene& scene, const CellParameters& p, double time,
                      const FrontViewOptions& opt, const std::string& png_path);

} // namespace airgrain
