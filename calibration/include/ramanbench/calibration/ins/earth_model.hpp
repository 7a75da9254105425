// WGS-84 Earth model for the strapdown navigation: radii of curvature, Earth rate and
// transport rate in the local NED frame, normal gravity with its height correction, and
// the conversion between small geodetic differences and local north/east/down metres.
#pragma once

#include <Eigen/Core>

namespace ramanbench::calibration::ins {

// WGS-84 defining constants (NIMA TR8350.2).
inline constexpr double k_wgs84_a_m = 6378137.0;
inline constexpr double k_wgs84_f = 1.0 / 298.257223563;
inline constexpr double k_wgs84_e2 = k_wgs84_f * (2.0 - k_wgs84_f);
inline constexpr double k_wgs84_gm_m3_s2 = 3.986004418e14;
inline constexpr double k_earth_rate_rad_s = 7.292115e-5;
inline constexpr double k_pi = 3.14159265358979323846;
inline constexpr double k_deg = k_pi / 180.0;

struct Radii {
  double meridian_m = 0;  // R_M, north-south radius of curvature
  double normal_m = 0;    // R_N, east-west (prime vertical) radius of curvature
};

Radii radii_of_curvature(double lat_rad);

// Somigliana normal gravity on the ellipsoid with the second-order height correction
// (Groves 2013, eqs. 2.134 and 2.140). Includes the centrifugal part: at rest f = -g.
double normal_gravity_m_s2(double lat_rad, double h_m);

// omega_ie^n = omega_ie [cos L, 0, -sin L]
Eigen::Vector3d earth_rate_ned(double lat_rad);

// omega_en^n = [v_E/(R_N+h), -v_N/(R_M+h), -v_E tan L/(R_N+h)]
Eigen::Vector3d transport_rate_ned(double lat_rad, double h_m, const Eigen::Vector3d& v_ned_m_s);

// (a - b) in local NED metres at a's latitude, for points a few km apart at most.
Eigen::Vector3d geodetic_difference_ned_m(double lat_a_rad, double lon_a_rad, double h_a_m, double lat_b_rad,
                                          double lon_b_rad, double h_b_m);

struct Geodetic {
  double lat_rad = 0, lon_rad = 0, h_m = 0;
};

// Moves a geodetic point by a small NED offset (metres).
Geodetic geodetic_offset(const Geodetic& p, const Eigen::Vector3d& d_ned_m);

}  // namespace ramanbench::calibration::ins
