// WGS-84 radii, gravity and rates against their closed-form values.
#include <gtest/gtest.h>

#include <cmath>

#include "ramanbench/calibration/ins/earth_model.hpp"

namespace ramanbench::calibration::ins {
namespace {

TEST(EarthModel, RadiiAtEquatorAndPole) {
  const Radii eq = radii_of_curvature(0.0);
  EXPECT_NEAR(eq.normal_m, k_wgs84_a_m, 1e-6);
  EXPECT_NEAR(eq.meridian_m, k_wgs84_a_m * (1 - k_wgs84_e2), 1e-6);
  const Radii pole = radii_of_curvature(k_pi / 2);
  EXPECT_NEAR(pole.normal_m, pole.meridian_m, 1e-6);
  EXPECT_NEAR(pole.normal_m, k_wgs84_a_m / std::sqrt(1 - k_wgs84_e2), 1e-6);  // 6 399 593.6 m
}

TEST(EarthModel, SomiglianaGravity) {
  EXPECT_NEAR(normal_gravity_m_s2(0.0, 0.0), 9.7803253359, 1e-10);
  EXPECT_NEAR(normal_gravity_m_s2(k_pi / 2, 0.0), 9.8321849378, 1e-7);  // WGS-84 polar normal gravity
  // Free-air gradient near the surface: about -3.086e-6 s^-2.
  const double grad = (normal_gravity_m_s2(40 * k_deg, 100.0) - normal_gravity_m_s2(40 * k_deg, 0.0)) / 100.0;
  EXPECT_NEAR(grad, -3.086e-6, 0.01e-6);
}

TEST(EarthModel, RatesAndDifferences) {
  const Eigen::Vector3d w = earth_rate_ned(40 * k_deg);
  EXPECT_NEAR(w.norm(), k_earth_rate_rad_s, 1e-18);
  EXPECT_NEAR(w.z(), -k_earth_rate_rad_s * std::sin(40 * k_deg), 1e-18);
  // 10 m/s east on the equator at h = 0: omega_en = [v/a, 0, 0].
  const Eigen::Vector3d wen = transport_rate_ned(0.0, 0.0, Eigen::Vector3d(0, 10, 0));
  EXPECT_NEAR(wen.x(), 10.0 / k_wgs84_a_m, 1e-15);
  EXPECT_NEAR(wen.z(), 0.0, 1e-15);
  const Geodetic p{40 * k_deg, -105 * k_deg, 1600};
  const Geodetic q = geodetic_offset(p, Eigen::Vector3d(100, -50, 3));
  const Eigen::Vector3d d = geodetic_difference_ned_m(q.lat_rad, q.lon_rad, q.h_m, p.lat_rad, p.lon_rad, p.h_m);
  EXPECT_NEAR(d.x(), 100, 1e-3);
  EXPECT_NEAR(d.y(), -50, 1e-3);
  EXPECT_NEAR(d.z(), 3, 1e-9);
}

}  // namespace
}  // namespace ramanbench::calibration::ins
