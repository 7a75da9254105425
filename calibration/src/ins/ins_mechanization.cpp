// Strapdown mechanisation (see ins_mechanization.hpp). Order per step: velocity with the
// attitude at the start of the interval, then position by the trapezoid rule, then
// attitude, so that each update uses the quantities it was derived with.
#include "ramanbench/calibration/ins/ins_mechanization.hpp"

#include <cmath>

#include "ramanbench/calibration/ins/earth_model.hpp"

namespace ramanbench::calibration::ins {

NavState mechanize(const NavState& s, const ImuIncrement& prev_inc, const ImuIncrement& inc) {
  const double dt = inc.dt_s;
  const Eigen::Vector3d& dth = inc.dtheta_rad;
  const Eigen::Vector3d& dv = inc.dvel_m_s;

  const Eigen::Vector3d w_ie = earth_rate_ned(s.lat_rad);
  const Eigen::Vector3d w_en = transport_rate_ned(s.lat_rad, s.h_m, s.v_ned_m_s);

  // Velocity: rotation compensation and two-sample sculling in the body frame, then the
  // rotation of the navigation frame over the interval (half-angle first order).
  const Eigen::Vector3d dv_rot = 0.5 * dth.cross(dv);
  const Eigen::Vector3d dv_scul = (prev_inc.dtheta_rad.cross(dv) + prev_inc.dvel_m_s.cross(dth)) / 12.0;
  const Eigen::Vector3d zeta = (w_ie + w_en) * dt;
  const Eigen::Matrix3d c_bn = s.q_bn.toRotationMatrix();
  const Eigen::Vector3d dv_f_n = (Eigen::Matrix3d::Identity() - 0.5 * skew(zeta)) * c_bn * (dv + dv_rot + dv_scul);
  const Eigen::Vector3d g_n(0.0, 0.0, normal_gravity_m_s2(s.lat_rad, s.h_m));
  const Eigen::Vector3d dv_gcor = (g_n - (2.0 * w_ie + w_en).cross(s.v_ned_m_s)) * dt;

  NavState out = s;
  out.t_s = inc.t_s;
  out.v_ned_m_s = s.v_ned_m_s + dv_f_n + dv_gcor;

  // Position: trapezoid on velocity, radii at the mid-point height and latitude.
  const Eigen::Vector3d v_mid = 0.5 * (s.v_ned_m_s + out.v_ned_m_s);
  out.h_m = s.h_m - v_mid.z() * dt;
  const double h_mid = 0.5 * (s.h_m + out.h_m);
  const Radii r0 = radii_of_curvature(s.lat_rad);
  out.lat_rad = s.lat_rad + v_mid.x() / (r0.meridian_m + h_mid) * dt;
  const double lat_mid = 0.5 * (s.lat_rad + out.lat_rad);
  const Radii rm = radii_of_curvature(lat_mid);
  out.lon_rad = s.lon_rad + v_mid.y() / ((rm.normal_m + h_mid) * std::cos(lat_mid)) * dt;

  // Attitude: body rotation with the two-sample coning term; navigation-frame rotation
  // from Earth and transport rates at the mid-point.
  const Eigen::Vector3d phi = dth + prev_inc.dtheta_rad.cross(dth) / 12.0;
  const Eigen::Vector3d w_in_mid = earth_rate_ned(lat_mid) + transport_rate_ned(lat_mid, h_mid, v_mid);
  out.q_bn = (quat_from_rotvec(-w_in_mid * dt) * s.q_bn * quat_from_rotvec(phi)).normalized();
  return out;
}

}  // namespace ramanbench::calibration::ins
