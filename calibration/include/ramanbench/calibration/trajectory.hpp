// Trajectories that drive the simulated sensor: the project's CSV (`t, omega_x, omega_y,
// omega_z, f_x, f_y, f_z` [+ `roll, pitch, yaw`], body FRD, SI units) and readers for the
// data in shared/data/ins (the drive_0708 IMU excerpt with its mounting rotation, RTKLIB
// .pos solutions, KF-GINS truth.nav), converting units and axes as their README documents.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::calibration {

struct Trajectory {
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> omega_rad_s;  // body-frame inertial rate
  std::vector<Eigen::Vector3d> f_mps2;       // body-frame specific force
  std::vector<Eigen::Vector3d> rpy_rad;      // optional reference attitude (empty if absent)
  [[nodiscard]] std::size_t size() const { return t_s.size(); }
};

struct TrajectoryCheck {
  double max_gap_factor = 2.5;  // a step longer than this many median steps is a gap
};

// Parses the CSV; errors name `name`, the line and the column.
Result<Trajectory> parse_trajectory_csv(std::string_view text, std::string_view name, TrajectoryCheck check = {});
Result<Trajectory> read_trajectory_csv(const std::filesystem::path& path, TrajectoryCheck check = {});
// Same checks for a trajectory built in memory (time strictly increasing, no gaps, finite).
Result<void> check_trajectory(const Trajectory& traj, std::string_view name, TrajectoryCheck check = {});
std::string format_trajectory_csv(const Trajectory& traj, int significant_digits = 9);

// Groves's Euler_to_CTM: row 1 = [c_th c_psi, c_th s_psi, -s_th]; it maps vectors from the
// frame the angles rotate from into the rotated frame.
Eigen::Matrix3d euler_to_ctm(double roll_rad, double pitch_rad, double yaw_rad);
// drive_0708: body FRD = C * IMU with C = Euler_to_CTM(180, -6.79, 185.35) deg.
Eigen::Matrix3d drive0708_imu_to_body();

// The converted excerpt `gps_sow wx wy wz fx fy fz` (IMU axes, rad/s and m/s^2), rotated
// into body FRD. t is the GPS second of week as in the file.
Result<Trajectory> read_drive0708_imu(const std::filesystem::path& path);

struct GnssEpoch {
  double t_s = 0;  // GPS second of week
  double lat_rad = 0, lon_rad = 0, h_m = 0;
  int quality = 0;  // 1 fix, 2 float
  Eigen::Vector3d pos_sigma_ned_m{0, 0, 0};
  Eigen::Vector3d vel_ned_mps{0, 0, 0};  // the file's vu (up) becomes vD = -vu
  Eigen::Vector3d vel_sigma_ned_mps{0, 0, 0};
};
Result<std::vector<GnssEpoch>> read_rtk_pos(const std::filesystem::path& path);

struct NavTruth {
  double t_s = 0;  // GPS second of week
  double lat_rad = 0, lon_rad = 0, h_m = 0;
  Eigen::Vector3d vel_ned_mps{0, 0, 0};
  Eigen::Vector3d rpy_rad{0, 0, 0};
};
// KF-GINS truth.nav: week sow lat lon (deg) h vN vE vD roll pitch yaw (deg).
Result<std::vector<NavTruth>> read_truth_nav(const std::filesystem::path& path);

// What a perfect IMU would have measured along a truth record (docs/calibration.md,
// "A trajectory from a truth attitude"), resampled to `step_s` (truth.nav has irregular 0.5-99.5 ms steps), with the truth
// attitude in roll/pitch/yaw. Rates come from differentiated attitude: a trajectory, not an
// AI-grade reference.
Result<Trajectory> trajectory_from_truth_nav(const std::vector<NavTruth>& nav, double step_s = 0.1);

// GPS second of week of a GPST calendar date and time (RTKLIB .pos time stamps).
double gps_second_of_week(int year, int month, int day, int hour, int minute, double second);

}  // namespace ramanbench::calibration
