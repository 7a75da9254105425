// Navigation state, IMU increments and attitude helpers shared by the strapdown
// mechanisation, the INS/GNSS filter and the orientation evaluation. Frames: body is FRD
// (forward, right, down), navigation is local NED; q_bn rotates body vectors into NED.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ramanbench::calibration::ins {

struct NavState {
  double t_s = 0;  // GPS seconds of week
  double lat_rad = 0, lon_rad = 0, h_m = 0;
  Eigen::Vector3d v_ned_m_s = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_bn = Eigen::Quaterniond::Identity();
};

// One IMU output interval (t_s - dt_s, t_s], in the body frame: angle and velocity
// increments, as KF-GINS's IMU{time, dt, dtheta, dvel}.
struct ImuIncrement {
  double t_s = 0;
  double dt_s = 0;
  Eigen::Vector3d dtheta_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d dvel_m_s = Eigen::Vector3d::Zero();
};

Eigen::Matrix3d skew(const Eigen::Vector3d& v);

// Rotation vector (axis * angle) to a unit quaternion; exact for any angle.
Eigen::Quaterniond quat_from_rotvec(const Eigen::Vector3d& rotvec_rad);

// C_b^n from roll, pitch, yaw (z-y-x Euler angles, Groves's convention); the inverse below
// returns [roll, pitch, yaw] with yaw in (-pi, pi].
Eigen::Matrix3d dcm_bn_from_euler(double roll_rad, double pitch_rad, double yaw_rad);
Eigen::Vector3d euler_from_dcm_bn(const Eigen::Matrix3d& c_bn);

// Groves's Euler_to_CTM: the matrix that takes vectors from the frame the angles rotate
// from into the rotated frame, i.e. C_n^b for attitude angles.
Eigen::Matrix3d euler_to_ctm(double roll_rad, double pitch_rad, double yaw_rad);

// Wraps an angle to (-pi, pi].
double wrap_pi(double angle_rad);

}  // namespace ramanbench::calibration::ins
