// The reference-trajectory run: IMU records and GNSS epochs (already parsed) through static
// levelling, heading from the GNSS course, and the INS/GNSS filter, with simulated GNSS
// outages whose withheld fixes are kept to measure the free-inertial error.
#pragma once

#include <Eigen/Core>
#include <span>
#include <string_view>
#include <vector>

#include "ramanbench/calibration/ins/gnss_pos_reader.hpp"
#include "ramanbench/calibration/ins/imu_text_reader.hpp"
#include "ramanbench/calibration/ins/ins_config.hpp"

namespace ramanbench::calibration::ins {

// GNSS fixes in [t_first_imu + start_s, ... + start_s + duration_s) are withheld.
struct Outage {
  double start_s = 0;
  double duration_s = 0;
};

// "START:DURATION" in seconds, both finite, DURATION > 0.
Result<Outage> parse_outage(std::string_view text);

// One output row per IMU sample, body FRD, bias-corrected rate and force.
struct TrajectoryRow {
  double t_s = 0;  // GPS seconds of week of the sample (IMU tag + imu_time_offset_s)
  Eigen::Vector3d omega_b_rad_s, f_b_m_s2, euler_rad;
  double lat_rad = 0, lon_rad = 0, h_m = 0;
  Eigen::Vector3d v_ned_m_s, gyro_bias_rad_s, accel_bias_m_s2, gyro_bias_sigma_rad_s, accel_bias_sigma_m_s2;
};

// A fix the filter did not see, with the INS antenna error against it (INS - GNSS).
struct WithheldFix {
  double t_s = 0;
  int outage = 0;      // index into the outage list
  bool fixed = false;  // Q = 1: usable as a reference
  Eigen::Vector3d pos_err_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_err_ned_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d pos_sigma_ned_m = Eigen::Vector3d::Zero();  // filter 1-sigma (IMU position)
};

struct InsRunStats {
  int imu_samples = 0;
  int imu_repeats_skipped = 0;  // non-increasing time tags
  int imu_irregular_steps = 0;  // steps over 1.5x the median step (integrated)
  int gnss_epochs = 0;
  int gnss_out_of_order = 0;
  int gnss_duplicates = 0;
  int gnss_used = 0;
  int gnss_float_used = 0;
  int gnss_float_dropped = 0;
  int gnss_withheld = 0;
  int gnss_waiting_for_heading = 0;  // moving but too slow for a course: not used
  int gnss_rejected = 0;             // NIS gate
  int gnss_outside_imu = 0;          // before the first or after the last IMU sample
  double static_end_t_s = 0;
  double heading_t_s = 0;
  double heading_correction_rad = 0;
  double nis_pos_mean = 0;  // mean position NIS (3 dof) over the used fixes
};

struct InsRun {
  std::vector<TrajectoryRow> rows;
  std::vector<WithheldFix> withheld;
  InsRunStats stats;
  double t_first_imu_tag_s = 0;  // outage times count from here
  int states = 15;               // 21 with scale factors
  ImuErrors final_errors;        // estimates after the last sample
  ImuErrors final_errors_sigma;  // their 1-sigma (scale factors 0 for the 15-state filter)
};

struct InsRunOptions {
  bool keep_rows = true;  // false for sweeps that only need the withheld fixes
};

Result<InsRun> run_ins(std::span<const ImuRecord> imu, std::vector<GnssEpoch> gnss, const InsConfig& config,
                       std::span<const Outage> outages, const InsRunOptions& options = {});

}  // namespace ramanbench::calibration::ins
