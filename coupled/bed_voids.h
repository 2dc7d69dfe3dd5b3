#pragma once
// The voids (bubbles) of the bed as the paper measures them (Sec. IV A 2, Fig. 8a, Fig. 11c): the
// front view of the cell rendered at a few pixels per grain diameter, without floor and labels,
// cut at the floor, then the image pipeline of analysis/image_analysis.h (top-hat, Otsu, closing,
// background components not connected to the air above the free surface). Written into
// series.csv as the void area S (m^2 of the front view) and S* = S/(H0 C).
#include "coupled/cell_scene.h"

namespace airgrain {

struct BedVoids {
  double void_area = 0;            // S, m^2
  double normalized_void_area = 0; // S* = S/(H0 C), C the imaged width
  double void_fraction = 0;        // void pixels / bed pixels
  int voids = 0;                   // number of voids
};

// `pixels_per_diameter`: resolution of the rendered view (the pipeline needs >= 4).
BedVoids measure_bed_voids(const CellScene& scene, const CellParameters& p, double time,
                           double pixels_per_diameter);

} // namespace airgrain
