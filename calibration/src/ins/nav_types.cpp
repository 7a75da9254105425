// Attitude helpers (see nav_types.hpp).
#include "ramanbench/calibration/ins/nav_types.hpp"

#include <cmath>

#include "ramanbench/calibration/ins/earth_model.hpp"

namespace ramanbench::calibration::ins {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Quaterniond quat_from_rotvec(const Eigen::Vector3d& rotvec_rad) {
  const double angle = rotvec_rad.norm();
  // Below 1e-8 rad the series sin(a/2)/a = 1/2 - a^2/48 is exact in double precision.
  const double half_sinc = angle < 1e-8 ? 0.5 - angle * angle / 48.0 : std::sin(0.5 * angle) / angle;
  Eigen::Quaterniond q(std::cos(0.5 * angle), half_sinc * rotvec_rad.x(), half_sinc * rotvec_rad.y(),
                       half_sinc * rotvec_rad.z());
  return q.normalized();
}

Eigen::Matrix3d euler_to_ctm(double roll_rad, double pitch_rad, double yaw_rad) {
  const double sr = std::sin(roll_rad), cr = std::cos(roll_rad);
  const double sp = std::sin(pitch_rad), cp = std::cos(pitch_rad);
  const double sy = std::sin(yaw_rad), cy = std::cos(yaw_rad);
  Eigen::Matrix3d c;
  c << cp * cy, cp * sy, -sp,                                    //
      -cr * sy + sr * sp * cy, cr * cy + sr * sp * sy, sr * cp,  //
      sr * sy + cr * sp * cy, -sr * cy + cr * sp * sy, cr * cp;
  return c;
}

Eigen::Matrix3d dcm_bn_from_euler(double roll_rad, double pitch_rad, double yaw_rad) {
  return euler_to_ctm(roll_rad, pitch_rad, yaw_rad).transpose();
}

Eigen::Vector3d euler_from_dcm_bn(const Eigen::Matrix3d& c_bn) {
  const double pitch = std::atan2(-c_bn(2, 0), std::hypot(c_bn(2, 1), c_bn(2, 2)));
  const double roll = std::atan2(c_bn(2, 1), c_bn(2, 2));
  const double yaw = std::atan2(c_bn(1, 0), c_bn(0, 0));
  return {roll, pitch, yaw};
}

double wrap_pi(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * k_pi);
  if (a <= -k_pi) a += 2.0 * k_pi;
  return a;
}

}  // namespace ramanbench::calibration::ins
