// WGS-84 radii, rates and normal gravity (see earth_model.hpp).
#include "ramanbench/calibration/ins/earth_model.hpp"

#include <cmath>

namespace ramanbench::calibration::ins {

Radii radii_of_curvature(double lat_rad) {
  const double s = std::sin(lat_rad);
  const double w2 = 1.0 - k_wgs84_e2 * s * s;
  const double w = std::sqrt(w2);
  return Radii{k_wgs84_a_m * (1.0 - k_wgs84_e2) / (w2 * w), k_wgs84_a_m / w};
}

double normal_gravity_m_s2(double lat_rad, double h_m) {
  // Somigliana: g0 = g_e (1 + k sin^2 L) / sqrt(1 - e^2 sin^2 L), with g_e at the equator.
  constexpr double g_equator = 9.7803253359;
  constexpr double k_somigliana = 0.001931853;
  const double s2 = std::sin(lat_rad) * std::sin(lat_rad);
  const double g0 = g_equator * (1.0 + k_somigliana * s2) / std::sqrt(1.0 - k_wgs84_e2 * s2);
  // Height correction to second order; m = omega^2 a^2 b / GM.
  constexpr double b = k_wgs84_a_m * (1.0 - k_wgs84_f);
  constexpr double m = k_earth_rate_rad_s * k_earth_rate_rad_s * k_wgs84_a_m * k_wgs84_a_m * b / k_wgs84_gm_m3_s2;
  const double first = 2.0 / k_wgs84_a_m * (1.0 + k_wgs84_f + m - 2.0 * k_wgs84_f * s2) * h_m;
  const double second = 3.0 * h_m * h_m / (k_wgs84_a_m * k_wgs84_a_m);
  return g0 * (1.0 - first + second);
}

Eigen::Vector3d earth_rate_ned(double lat_rad) {
  return {k_earth_rate_rad_s * std::cos(lat_rad), 0.0, -k_earth_rate_rad_s * std::sin(lat_rad)};
}

Eigen::Vector3d transport_rate_ned(double lat_rad, double h_m, const Eigen::Vector3d& v_ned_m_s) {
  const Radii r = radii_of_curvature(lat_rad);
  const double rnh = r.normal_m + h_m;
  return {v_ned_m_s.y() / rnh, -v_ned_m_s.x() / (r.meridian_m + h_m), -v_ned_m_s.y() * std::tan(lat_rad) / rnh};
}

Eigen::Vector3d geodetic_difference_ned_m(double lat_a_rad, double lon_a_rad, double h_a_m, double lat_b_rad,
                                          double lon_b_rad, double h_b_m) {
  const Radii r = radii_of_curvature(lat_a_rad);
  return {(lat_a_rad - lat_b_rad) * (r.meridian_m + h_a_m),
          (lon_a_rad - lon_b_rad) * (r.normal_m + h_a_m) * std::cos(lat_a_rad), -(h_a_m - h_b_m)};
}

Geodetic geodetic_offset(const Geodetic& p, const Eigen::Vector3d& d_ned_m) {
  const Radii r = radii_of_curvature(p.lat_rad);
  return Geodetic{p.lat_rad + d_ned_m.x() / (r.meridian_m + p.h_m),
                  p.lon_rad + d_ned_m.y() / ((r.normal_m + p.h_m) * std::cos(p.lat_rad)), p.h_m - d_ned_m.z()};
}

}  // namespace ramanbench::calibration::ins
