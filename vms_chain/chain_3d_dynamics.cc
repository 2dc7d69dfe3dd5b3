#include "vms_chain/chain_3d_dynamics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace airgrain::chain {

NewmarkCoefficients::NewmarkCoefficients(double g) : gamma(g), beta(0.25 * (g + 0.5) * (g + 0.5)) {
  if (!(g >= 0.5) || !(g <= 1)) throw std::invalid_argument("Newmark: gamma must be in [0.5, 1]");
}

double bead_pair_overlap(double radius, double spacing, const std::array<double, 2>& du) {
  return 2 * radius - std::hypot(spacing + du[0], du[1]);
}

double rigid_motion_gap_correction(const std::array<double, 2>& rho_a,
                                   const std::array<double, 2>& rho_b,
                                   const std::array<double, 2>& c_a,
                                   const std::array<double, 2>& c_b, double theta_a, double theta_b,
                                   double g_lin, double d_y) {
  const double lx = c_b[0] - c_a[0], ly = c_b[1] - c_a[1], l = std::hypot(lx, ly);
  const double nx = lx / l, ny = ly / l;
  // r = (Rot(theta) - I - theta e_z x) rho: the rotation's part beyond the linear one
  const auto beyond_linear = [](const std::array<double, 2>& rho, double theta) {
    const double c = std::cos(theta), sn = std::sin(theta);
    return std::array<double, 2>{(c - 1) * rho[0] - (sn - theta) * rho[1],
                                 (sn - theta) * rho[0] + (c - 1) * rho[1]};
  };
  const auto ra = beyond_linear(rho_a, theta_a), rb = beyond_linear(rho_b, theta_b);
  return (nx - 1) * g_lin + ny * d_y + nx * (rb[0] - ra[0]) + ny * (rb[1] - ra[1]);
}

double exponential_growth_rate(const std::vector<double>& t, const std::vector<double>& amplitude,
                               double t_from, double t_to) {
  double n = 0, st = 0, sy = 0, stt = 0, sty = 0, envelope = 0;
  for (std::size_t i = 0; i < t.size() && i < amplitude.size(); ++i) {
    envelope = std::max(envelope, amplitude[i]);
    if (t[i] < t_from || t[i] > t_to || !(envelope > 0)) continue;
    const double y = std::log(envelope);
    n += 1;
    st += t[i];
    sy += y;
    stt += t[i] * t[i];
    sty += t[i] * y;
  }
  if (n < 3) return 0;
  const double d = n * stt - st * st;
  return d > 0 ? (n * sty - st * sy) / d : 0.0;
}

} // namespace airgrain::chain
