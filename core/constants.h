#pragma once
// Physical constants and the paper's fixed values (SI units).
namespace airgrain::constants {
inline constexpr double pi = 3.14159265358979323846;
inline constexpr double standard_gravity = 9.81;         // m/s^2, as used for Gamma = A omega^2 / g
inline constexpr double atmospheric_pressure = 101325.0; // Pa
} // namespace airgrain::constants
