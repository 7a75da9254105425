// Settings of the INS/GNSS reference-trajectory run, their defaults for the drive 0708 data
// (shared/data/ins/README.md) and a reader for `ramanbench ins --config FILE`: one
// `key = value` per line (a TOML subset: numbers, true/false, [x, y, z]; '#' comments).
#pragma once

#include <Eigen/Core>
#include <string_view>

#include "ramanbench/calibration/ins/ins_filter.hpp"
#include "ramanbench/base/error.hpp"

namespace ramanbench::calibration::ins {

struct InsConfig {
  // Time and mounting.
  double imu_time_offset_s = -0.125;                      // added to IMU time tags (logging latency of the source)
  Eigen::Vector3d mount_euler_deg{180.0, -6.79, 185.35};  // body FRD = C * IMU, C = Euler_to_CTM(...)
  Eigen::Vector3d imu_lever_m{0.0, 0.0, -0.65};           // from the system origin, FRD
  Eigen::Vector3d antenna_lever_m{0.0, -0.05, -0.65};

  // Sensor noise (see INS.md for how these were chosen from the static start).
  InsNoise noise{1e-3, 1e-2, 5e-4, 2e-2, 3600.0, 3600.0};
  double init_roll_pitch_sigma_deg = 1.0;
  double init_yaw_sigma_deg = 5.0;  // after heading from GNSS course (sideslip, course noise)
  double init_gyro_bias_sigma_rad_s = 5e-4;
  double init_accel_bias_sigma_m_s2 = 5e-2;
  // Scale factors: `scale_factors = true` runs the 21-state filter (gyro and accelerometer
  // scale factors as Gauss-Markov states, noise.*_scale_sigma, noise.scale_tau_s).
  bool scale_factors = false;
  double init_gyro_scale_sigma = 1e-2;
  double init_accel_scale_sigma = 1e-2;

  // GNSS use.
  double gnss_pos_sigma_floor_m = 0.02;
  double gnss_vel_sigma_floor_m_s = 0.05;
  bool use_gnss_velocity = true;
  bool use_float_fixes = true;
  double float_pos_sigma_m = 0.3;  // floor for Q != 1 fixes
  double nis_gate = 0;             // 0: no innovation gating
  // Vehicle constraint (zero lateral/vertical body velocity), applied every nhc_interval_s
  // once the heading is known; 0 turns it off (free-inertial outages). INS.md reports both.
  double nhc_sigma_m_s = 0.1;
  double nhc_interval_s = 0.1;

  // Alignment and input checks.
  double static_speed_m_s = 0.2;   // GNSS speed below which the vehicle counts as static
  double heading_speed_m_s = 3.0;  // speed at which the course sets the heading
  double min_static_s = 5.0;       // levelling needs at least this much static data
  double max_imu_gap_s = 0.5;      // longer IMU time jumps are errors
};

Result<InsConfig> parse_ins_config(std::string_view text, std::string_view name, InsConfig base = {});

}  // namespace ramanbench::calibration::ins
