#pragma once
// Air-grain forces of paper Eq. (10) for one grain of diameter d in air of density rho and
// viscosity mu, with w = u - v the slip velocity and phi the air fraction at the grain
// (DESIGN.md §3.4). Drag is returned as the coefficient k of F_d = k w (N s/m), which the DEM
// integrates implicitly (granular/fluid_load.h).
#include <algorithm>
#include <cmath>

#include "core/vec3.h"

namespace airgrain {

enum class DragModel { wen_yu, ergun, gidaspow, di_felice, beetstra };

namespace air_forces {

inline double reynolds(double rho, double mu, double phi, double slip, double d) {
  return rho * phi * slip * d / mu; // particle Reynolds number on the superficial slip
}

// Schiller & Naumann (1933) drag coefficient of a sphere, 0.44 above Re = 1000.
inline double schiller_naumann_cd(double re) {
  if (re <= 0) return 0;
  return re < 1000 ? 24.0 / re * (1 + 0.15 * std::pow(re, 0.687)) : 0.44;
}

// Wen & Yu (1966): F = (pi d^2 / 8) C_d rho |w| w phi^(-1.65), i.e. beta = (3/4) C_d rho phi
// (1 - phi) |w| / d phi^(-2.65) per unit volume; C_d of Schiller-Naumann at Re = rho phi |w| d/mu.
// C_d |w| = 24 mu / (rho phi d) (1 + 0.15 Re^0.687) is written without dividing by |w|, so the
// Re -> 0 limit is the Stokes drag 3 pi mu d w phi^(-2.65).
inline double wen_yu_k(double rho, double mu, double phi, double slip, double d) {
  const double re = reynolds(rho, mu, phi, slip, d);
  const double cd_slip =
      re < 1000 ? 24 * mu / (rho * phi * d) * (1 + 0.15 * std::pow(re, 0.687)) : 0.44 * slip;
  return M_PI * d * d / 8 * cd_slip * rho * std::pow(phi, -1.65);
}

// Ergun (1952) as a drag coefficient (Gidaspow 1994, model A):
// beta = 150 (1 - phi)^2 mu / (phi d^2) + 1.75 (1 - phi) rho |w| / d, k = beta V_p / (1 - phi),
// so that a fixed bed gives -dp/dx = 150 mu (1-phi)^2 U/(phi^3 d^2) + 1.75 rho (1-phi) U^2/(phi^3
// d) with U = phi w the superficial velocity.
inline double ergun_k(double rho, double mu, double phi, double slip, double d) {
  const double vp = M_PI * d * d * d / 6;
  return vp * (150 * (1 - phi) * mu / (phi * d * d) + 1.75 * rho * slip / d);
}

// Gidaspow (1994): Ergun below phi = 0.8, Wen-Yu above.
inline double gidaspow_k(double rho, double mu, double phi, double slip, double d) {
  return phi < 0.8 ? ergun_k(rho, mu, phi, slip, d) : wen_yu_k(rho, mu, phi, slip, d);
}

// Di Felice (1994): F = (pi d^2 / 8) C_d0 rho phi^2 |w| w phi^(-chi), C_d0 = (0.63
// + 4.8/sqrt(Re))^2 (Dallavalle 1948), chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2), Re = rho phi
// |w| d / mu.
inline double di_felice_k(double rho, double mu, double phi, double slip, double d) {
  const double re = std::max(reynolds(rho, mu, phi, slip, d), 1e-12);
  const double cd_slip =
      std::pow(0.63 * std::sqrt(slip) + 4.8 * std::sqrt(mu / (rho * phi * d)), 2);
  // C_d0 |w| written without dividing by a vanishing |w|: (0.63 sqrt|w| + 4.8 sqrt(mu/(rho phi
  // d)))^2
  const double lg = std::log10(re);
  const double chi = 3.7 - 0.65 * std::exp(-0.5 * (1.5 - lg) * (1.5 - lg));
  return M_PI * d * d / 8 * cd_slip * rho * phi * phi * std::pow(phi, -chi);
}

// Beetstra, van der Hoef & Kuipers (2007), the fit to lattice-Boltzmann drag on random arrays of
// monodisperse spheres (Stokes part: van der Hoef, Beetstra & Kuipers 2005): with phi_s = 1 - phi
// and Re = rho phi |w| d / mu, the drag F_d = k w normalised by 3 pi mu d phi w is
// F = 10 phi_s / phi^2 + phi^2 (1 + 1.5 sqrt(phi_s))
//     + 0.413 Re / (24 phi^2) (1/phi + 3 phi phi_s + 8.4 Re^-0.343)
//       / (1 + 10^(3 phi_s) Re^(-(1 + 4 phi_s)/2)),
// so k = 3 pi mu d phi F. It tends to Stokes' 3 pi mu d w for an isolated sphere and lies above
// Ergun in the Stokes limit (x 1.28 at phi_s = 0.4: Ergun's 150 fits real packed beds, not
// random arrays). Checked term by term against an independent implementation, OpenFOAM's
// multiphaseEuler Beetstra drag model (C_d Re = 24 phi (F0 + F1) on the same superficial Re).
inline double beetstra_k(double rho, double mu, double phi, double slip, double d) {
  const double phi_s = 1 - phi;
  double f = 10 * phi_s / (phi * phi) + phi * phi * (1 + 1.5 * std::sqrt(phi_s));
  const double re = reynolds(rho, mu, phi, slip, d);
  if (re > 0)
    f += 0.413 * re / (24 * phi * phi) * (1 / phi + 3 * phi * phi_s + 8.4 * std::pow(re, -0.343)) /
         (1 + std::pow(10.0, 3 * phi_s) * std::pow(re, -0.5 * (1 + 4 * phi_s)));
  return 3 * M_PI * mu * d * phi * f;
}

inline double drag_k(DragModel m, double rho, double mu, double phi, double slip, double d) {
  switch (m) {
  case DragModel::wen_yu:
    return wen_yu_k(rho, mu, phi, slip, d);
  case DragModel::ergun:
    return ergun_k(rho, mu, phi, slip, d);
  case DragModel::gidaspow:
    return gidaspow_k(rho, mu, phi, slip, d);
  case DragModel::di_felice:
    return di_felice_k(rho, mu, phi, slip, d);
  case DragModel::beetstra:
    return beetstra_k(rho, mu, phi, slip, d);
  }
  return 0;
}

// Saffman (1965) shear lift with Mei's (1992) correction:
// F = 1.615 d^2 sqrt(rho mu / |W|) f (w x W), W = curl u,
// f = (1 - 0.3314 sqrt(a)) exp(-Re/10) + 0.3314 sqrt(a) for Re <= 40, 0.0524 sqrt(a Re) above,
// a = Re_s / (2 Re), Re_s = rho |W| d^2 / mu, Re = rho |w| d / mu.
inline Vec3 saffman_mei_lift(double rho, double mu, double d, const Vec3& w, const Vec3& curl_u) {
  const double W = norm(curl_u), slip = norm(w);
  if (W <= 0 || slip <= 0) return {};
  const double re = rho * slip * d / mu, re_s = rho * W * d * d / mu;
  const double a = re_s / (2 * re);
  const double f = re <= 40
                       ? (1 - 0.3314 * std::sqrt(a)) * std::exp(-re / 10) + 0.3314 * std::sqrt(a)
                       : 0.0524 * std::sqrt(a * re);
  return 1.615 * d * d * std::sqrt(rho * mu / W) * f * cross(w, curl_u);
}

// Magnus lift of a spinning sphere (Oesterle & Bui Dinh 1998):
// F = (pi/8) d^2 rho C_L |w| (Om x w) / |Om|, Om = (1/2) curl u - omega_p,
// C_L = 0.45 + (Re_r/Re - 0.45) exp(-0.05684 Re_r^0.4 Re^0.3), Re_r = rho |Om| d^2 / mu,
// which tends to Rubinow & Keller's (pi/8) d^3 rho Om x w at small Re.
inline Vec3 magnus_lift(double rho, double mu, double d, const Vec3& w, const Vec3& Om) {
  const double o = norm(Om), slip = norm(w);
  if (o <= 0 || slip <= 0) return {};
  const double re = rho * slip * d / mu, re_r = rho * o * d * d / mu;
  const double cl =
      0.45 + (re_r / re - 0.45) * std::exp(-0.05684 * std::pow(re_r, 0.4) * std::pow(re, 0.3));
  return M_PI / 8 * d * d * rho * cl * slip / o * cross(Om, w);
}

// Air torque on a sphere spinning at Om relative to the air (Om = (1/2) curl u - omega_p):
// T = (rho/2) (d/2)^5 C_R |Om| Om, C_R = 64 pi / Re_r for Re_r <= 32 (Stokes: 8 pi mu r^3 Om),
// 12.9 / sqrt(Re_r) + 128.4 / Re_r above (Dennis, Singh & Ingham 1980).
inline Vec3 rotational_drag_torque(double rho, double mu, double d, const Vec3& Om) {
  const double o = norm(Om);
  if (o <= 0) return {};
  const double re_r = rho * o * d * d / mu;
  const double r = d / 2;
  if (re_r <= 32) return 8 * M_PI * mu * r * r * r * Om;
  const double cr = 12.9 / std::sqrt(re_r) + 128.4 / re_r;
  return 0.5 * rho * std::pow(r, 5) * cr * o * Om;
}

} // namespace air_forces
} // namespace airgrain
