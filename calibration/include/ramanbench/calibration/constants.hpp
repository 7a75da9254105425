// Physical constants of the calibration engine (docs/calibration.md, "Constants"): Rb-87 D2 data
// (Steck), CODATA 2018, standard gravity. One place, so every model uses the same numbers.
#pragma once

#include <numbers>

namespace ramanbench::calibration {

inline constexpr double k_pi = std::numbers::pi;
inline constexpr double k_two_pi = 2.0 * std::numbers::pi;
inline constexpr double k_speed_of_light_mps = 299'792'458.0;
inline constexpr double k_hbar_js = 1.054571817e-34;
inline constexpr double k_g0_mps2 = 9.80665;
inline constexpr double k_rb87_mass_kg = 1.443160648e-25;
inline constexpr double k_d2_wavelength_m = 780.241209686e-9;
inline constexpr double k_d1_wavelength_m = 794.978851156e-9;
inline constexpr double k_hfs_hz = 6.834682610904290e9;
inline constexpr double k_d2_linewidth_rad_s = k_two_pi * 6.0666e6;
inline constexpr double k_earth_rate_rad_s = 7.292115e-5;

// k = 2 pi / lambda_D2, and the counter-propagating two-photon k_eff = k1 + k2 with
// omega2 = omega1 - omega_HFS: 4 pi / lambda_D2 less omega_HFS / c.
inline constexpr double k_d2_wavenumber_per_m = k_two_pi / k_d2_wavelength_m;
inline constexpr double k_nominal_k_eff_per_m =
    2.0 * k_d2_wavenumber_per_m - k_two_pi * k_hfs_hz / k_speed_of_light_mps;

}  // namespace ramanbench::calibration
