// The trajectory CSV that `ramanbench simulate-ai` reads: header
// t,omega_x,omega_y,omega_z,f_x,f_y,f_z,roll,pitch,yaw (s, rad/s body FRD, m/s^2, rad), then
// lat,lon (rad), h (m), v_n,v_e,v_d (m/s), the estimated gyro (rad/s) and accelerometer (m/s^2)
// biases and their 1-sigma.
#pragma once

#include <span>
#include <string>

#include "ramanbench/calibration/ins/ins_pipeline.hpp"

namespace ramanbench::calibration::ins {

inline constexpr const char* k_trajectory_header =
    "t,omega_x,omega_y,omega_z,f_x,f_y,f_z,roll,pitch,yaw,lat,lon,h,v_n,v_e,v_d,"
    "bg_x,bg_y,bg_z,ba_x,ba_y,ba_z,sd_bg_x,sd_bg_y,sd_bg_z,sd_ba_x,sd_ba_y,sd_ba_z";

std::string format_trajectory_csv(std::span<const TrajectoryRow> rows);

}  // namespace ramanbench::calibration::ins
