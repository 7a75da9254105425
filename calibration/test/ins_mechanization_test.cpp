// Strapdown mechanisation against closed-form motions: at rest at a latitude (attitude,
// velocity and position hold while the gyros see Earth rate and the accelerometers
// gravity), constant velocity along a meridian, and a constant-rate rotation.
#include <gtest/gtest.h>

#include <cmath>

#include "ramanbench/calibration/ins/earth_model.hpp"
#include "ramanbench/calibration/ins/ins_mechanization.hpp"

namespace ramanbench::calibration::ins {
namespace {

TEST(InsMechanization, StationaryForOneHour) {
  NavState s;
  s.lat_rad = 40.1 * k_deg;
  s.lon_rad = -105.1 * k_deg;
  s.h_m = 1600;
  const Eigen::Matrix3d c_bn = dcm_bn_from_euler(2 * k_deg, -3 * k_deg, 30 * k_deg);
  s.q_bn = Eigen::Quaterniond(c_bn);
  const double dt = 0.01;
  ImuIncrement inc;
  inc.dt_s = dt;
  inc.dtheta_rad = c_bn.transpose() * earth_rate_ned(s.lat_rad) * dt;
  inc.dvel_m_s = c_bn.transpose() * Eigen::Vector3d(0, 0, -normal_gravity_m_s2(s.lat_rad, s.h_m)) * dt;
  ImuIncrement prev = inc;
  const NavState s0 = s;
  for (int k = 1; k <= 360000; ++k) {
    inc.t_s = k * dt;
    s = mechanize(s, prev, inc);
    prev = inc;
  }
  EXPECT_LT(s.v_ned_m_s.norm(), 1e-6);
  const Eigen::Vector3d dp = geodetic_difference_ned_m(s.lat_rad, s.lon_rad, s.h_m, s0.lat_rad, s0.lon_rad, s0.h_m);
  EXPECT_LT(dp.norm(), 1e-3);
  EXPECT_LT(Eigen::AngleAxisd(s.q_bn * s0.q_bn.conjugate()).angle(), 1e-8);
}

TEST(InsMechanization, ConstantVelocityOnAMeridian) {
  // Level, heading north at 20 m/s: the body turns with the transport rate, the
  // accelerometers see gravity, Coriolis and the centripetal term (derived in the header).
  const double v = 20, dt = 0.01, h = 100;
  NavState s;
  s.lat_rad = 30 * k_deg;
  s.h_m = h;
  s.v_ned_m_s = Eigen::Vector3d(v, 0, 0);
  auto truth_lat = [&](double lat, double t_step) {
    return lat + v / (radii_of_curvature(lat).meridian_m + h) * t_step;
  };
  double lat_true = s.lat_rad;
  ImuIncrement prev;
  const int steps = 10000;  // 100 s, 2 km
  for (int k = 1; k <= steps; ++k) {
    const double lat_mid = truth_lat(lat_true, 0.5 * dt);
    const double rmh = radii_of_curvature(lat_mid).meridian_m + h;
    const Eigen::Vector3d w_in = earth_rate_ned(lat_mid) + Eigen::Vector3d(0, -v / rmh, 0);
    const double we = k_earth_rate_rad_s;
    const Eigen::Vector3d f_n(0, -2 * we * std::sin(lat_mid) * v, v * v / rmh - normal_gravity_m_s2(lat_mid, h));
    ImuIncrement inc;
    inc.t_s = k * dt;
    inc.dt_s = dt;
    inc.dtheta_rad = w_in * dt;  // body = nav (level, north)
    inc.dvel_m_s = f_n * dt;
    s = mechanize(s, k == 1 ? inc : prev, inc);
    prev = inc;
    lat_true = truth_lat(lat_true, dt);
  }
  const Radii r = radii_of_curvature(lat_true);
  EXPECT_NEAR((s.lat_rad - lat_true) * (r.meridian_m + h), 0.0, 0.01);
  EXPECT_NEAR(s.lon_rad * r.normal_m, 0.0, 0.01);
  EXPECT_NEAR(s.h_m, h, 0.01);
  EXPECT_NEAR(s.v_ned_m_s.x(), v, 1e-4);
  EXPECT_NEAR(s.v_ned_m_s.y(), 0.0, 1e-4);
  EXPECT_NEAR(s.v_ned_m_s.z(), 0.0, 1e-4);
  const Eigen::Vector3d e = euler_from_dcm_bn(s.q_bn.toRotationMatrix());
  EXPECT_LT(e.norm(), 1e-6);
}

TEST(InsMechanization, ConstantRateRotationIsExact) {
  // A steady 30 deg/s roll for 12 s (one turn and a fifth): equal increments make the coning
  // term vanish, so only the (tiny) navigation-frame rotation differs from the closed form.
  NavState s;
  const double dt = 0.01, rate = 30 * k_deg;
  ImuIncrement inc;
  inc.dt_s = dt;
  inc.dtheta_rad = Eigen::Vector3d(rate * dt, 0, 0);
  for (int k = 1; k <= 1200; ++k) {
    inc.t_s = k * dt;
    s = mechanize(s, inc, inc);
  }
  const Eigen::Vector3d e = euler_from_dcm_bn(s.q_bn.toRotationMatrix());
  EXPECT_NEAR(e.x(), wrap_pi(rate * 12), 1e-3);  // Earth rate over 12 s: < 1e-3 rad
}

TEST(NavTypes, EulerRoundTripAndGrovesMounting) {
  const Eigen::Matrix3d c = dcm_bn_from_euler(0.1, -0.2, 2.5);
  const Eigen::Vector3d e = euler_from_dcm_bn(c);
  EXPECT_NEAR(e.x(), 0.1, 1e-12);
  EXPECT_NEAR(e.y(), -0.2, 1e-12);
  EXPECT_NEAR(e.z(), 2.5, 1e-12);
  // The README's mounting part [180, 0, 180] deg: x_b = -x_imu, y_b = y_imu, z_b = -z_imu.
  const Eigen::Matrix3d m = euler_to_ctm(k_pi, 0, k_pi);
  EXPECT_TRUE(m.isApprox(Eigen::Vector3d(-1, 1, -1).asDiagonal().toDenseMatrix(), 1e-12));
}

}  // namespace
}  // namespace ramanbench::calibration::ins
