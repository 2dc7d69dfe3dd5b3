#pragma once
// Shear viscosity by the Green–Kubo relation, paper Eq. (3) as corrected in DESIGN.md §9: the
// integrand is the autocorrelation of an off-diagonal stress component (Allen & Tildesley,
// Computer Simulation of Liquids, §2.7):
//
//   η = (V_k / T) ∫_0^{t_c} <δσ_αβ(t) δσ_αβ(0)> dt,   α ≠ β,
//
// with V_k the sampling volume (m³), T the granular temperature in energy units (J, the mean of
// m <C²>/3 over the grains) and δσ = σ − <σ>. The integral is the trapezoidal rule on the sampled
// autocorrelation up to the cutoff t_c; its statistical error comes from the scatter of the same
// integral over n_blocks contiguous blocks of the series (σ/√n_blocks).
#include <cstddef>
#include <vector>

namespace airgrain::analysis {

struct GreenKubo {
  double dt = 0;
  double cutoff_time = 0;
  std::vector<double> autocorrelation; // C(k dt), k = 0 .. cutoff
  double integral = 0;                 // ∫ C dt, Pa² s
  double integral_error = 0;
  double viscosity = 0; // Pa s (0 when volume or temperature are not given)
  double viscosity_error = 0;
};

// cutoff_time ≤ 0: up to the first zero crossing of the autocorrelation. Needs at least
// 4 n_blocks samples per cutoff length; throws std::invalid_argument otherwise.
GreenKubo green_kubo(const std::vector<double>& stress, double dt, double cutoff_time,
                     double volume = 0, double temperature = 0, int n_blocks = 10);

} // namespace airgrain::analysis
