#pragma once
// One image pipeline for photographs and rendered views of the cell (paper Sec. IV A 2, Fig. 8a):
//
//  1. gray levels (PNG), inverted when the grains are dark so that grains are bright;
//  2. background illumination by morphological opening (erosion then dilation) with a disc larger
//     than a grain, which removes the grains and keeps the slowly varying level between them;
//     the top-hat I − opening(I) has a uniform background (Gonzalez & Woods, Digital Image
//     Processing, §9.6);
//  3. binarization at Otsu's threshold (IEEE Trans. SMC 9, 62, 1979): the level that maximizes
//     the between-class variance ω₀ω₁(μ₀ − μ₁)²;
//  4. the grain mask closed (dilation then erosion) with a small disc, filling the interstices, so
//     that the bed is one solid region;
//  5. connected components of the background: the one(s) touching the top edge are the air above
//     the free surface, the others touching an edge are outside the measured bed (the floor, a
//     void cut by the picture's edge) unless `voids_at_border`, and every other one is a void
//     (a bubble) inside the bed.
//
// Reported: the void surface fraction (void pixels / bed pixels), the void area S, void and
// grain-cluster sizes, the free-surface profile H(x) (topmost bed pixel of each column), the tilt
// angle tan⁻¹[(H_h − H_l)/2(R₀ + t)] (Sec. IV A 1, with H_h, H_l the heights of the least-squares
// line through H(x) at the two edges of the image, the two walls of the front view, whose width is
// 2(R₀ + t) in the paper's formula), and the
// normalized void area S* = S/(H₀ C) (Sec. IV D, Fig. 11c).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace airgrain::analysis {

struct GrayImage {
  int width = 0, height = 0;
  std::vector<float> v; // row-major, row 0 at the top
  float& at(int x, int y) { return v[std::size_t(y) * width + x]; }
  float at(int x, int y) const { return v[std::size_t(y) * width + x]; }
};

struct BinaryImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> v; // 0 or 1
  std::uint8_t at(int x, int y) const { return v[std::size_t(y) * width + x]; }
};

// Throws InputError naming the file when it is missing or not a PNG.
GrayImage load_gray_png(const std::string& path);

// Grey-level and binary morphology with a disc of radius r pixels; pixels outside the image are
// ignored (they neither erode nor dilate).
GrayImage erode(const GrayImage& in, int r);
GrayImage dilate(const GrayImage& in, int r);
GrayImage opening(const GrayImage& in, int r);
BinaryImage erode(const BinaryImage& in, int r);
BinaryImage dilate(const BinaryImage& in, int r);
BinaryImage closing(const BinaryImage& in, int r);

// Otsu's threshold on a 256-bin histogram between the image's min and max.
double otsu_threshold(const GrayImage& in);

struct Components {
  std::vector<int> label;           // −1 outside the chosen value
  std::vector<std::size_t> area;    // pixels, per label
  std::vector<bool> touches_top;    // per label
  std::vector<bool> touches_border; // per label: any of the four edges
};
// Components of the pixels equal to `value` (4- or 8-connected).
Components connected_components(const BinaryImage& in, std::uint8_t value, bool eight_connected);

struct BedImageOptions {
  bool grains_bright = true;       // rendered views: light grains on a dark background
  int background_radius = 6;       // px, larger than a grain's radius
  int closing_radius = 2;          // px, about the half-width of the interstices
  double pixel_size = 0;           // m per pixel; ≤ 0: the image width spans 2(R₀ + t)
  double inner_radius = 0.03;      // R₀, m
  double gap = 0.0021;             // t, m
  double fill_height = 0.042;      // H₀, m
  double circumference = 0;        // C, m; ≤ 0: the imaged width (S* of the visible part)
  std::size_t min_void_pixels = 0; // smaller background components count as bed
  bool voids_at_border = false;    // count background touching the sides/bottom as voids
  int surface_window = 0; // px, running-median window of H(x); ≤ 0: width/50 (odd, ≥ 3)
  // Horizontal distance between the two edges where H_h and H_l are read, m; ≤ 0: 2(R₀ + t), the
  // front view of the annulus (the paper's formula). An unrolled slab view spans its own length.
  double tilt_span = 0;
};

struct BedImageAnalysis {
  int width = 0, height = 0;
  double pixel_size = 0;
  double threshold = 0;           // on the top-hat image
  BinaryImage grains, bed, voids; // bed: not air (grains, interstices and voids)
  std::size_t bed_pixels = 0, void_pixels = 0;
  double void_fraction = 0;                // void pixels / bed pixels
  double void_area = 0;                    // S, m²
  double normalized_void_area = 0;         // S* = S/(H₀ C)
  std::vector<double> void_areas;          // m², one per void
  std::vector<double> grain_cluster_areas; // m², one per 8-connected grain cluster
  std::vector<double> surface_height;      // m above the image bottom, per column (median-smoothed)
  double height_high = 0, height_low = 0;  // H_h, H_l, m (fitted line at the image edges)
  double tilt_angle = 0;                   // rad
};

BedImageAnalysis analyze_bed_image(const GrayImage& image, const BedImageOptions& options);

// tan⁻¹[(H_h − H_l)/2(R₀ + t)], rad.
double tilt_angle(double height_high, double height_low, double inner_radius, double gap);
// S* = S/(H₀ C).
double normalized_void_area(double void_area, double fill_height, double circumference);
// The paper's fit, Eq. (11), as printed:
//   S* = −5.26e2 e^{−0.04/Γ*} − 5e2 e^{−0.02/Γ*} + 1.82e1 Γ* − 4.03 Γ*³ + 1.08 Γ*⁴.
// As printed it is negative over the plotted range 0.2 ≤ Γ* ≤ 2.2 (e.g. −980 at Γ* = 1), so some
// coefficient or sign was lost in print; it is offered for comparison, not as a model.
double void_area_eq11(double reduced_acceleration);

} // namespace airgrain::analysis
