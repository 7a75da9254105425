// Reader for the converted IMU text file (imu_drive0708_*.txt): '#' comment lines, then rows
// "gps_sow wx wy wz fx fy fz" in s, rad/s and m/s^2, in IMU sensor axes. Parsing only; the
// filter never sees files.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string_view>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::calibration::ins {

struct ImuRecord {
  double t_s = 0;  // GPS seconds of week, as tagged in the file
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();
  int line = 0;  // 1-based line in the file, for messages
};

// `name` is used in messages ("name:line: ..."). Any malformed or non-finite row is an error.
Result<std::vector<ImuRecord>> parse_imu_text(std::string_view text, std::string_view name);
Result<std::vector<ImuRecord>> read_imu_text(const std::filesystem::path& path);

}  // namespace ramanbench::calibration::ins
