// Accuracy of the reference trajectory measured with simulated GNSS outages: the INS error
// against the withheld RTK fixes at the end of each outage, and its spread over many
// outages across the drive (median, 95th percentile).
#pragma once

#include <span>
#include <vector>

#include "ramanbench/calibration/ins/ins_pipeline.hpp"

namespace ramanbench::calibration::ins {

struct OutageResult {
  Outage outage;
  bool valid = false;  // a fixed (Q = 1) withheld epoch exists and the heading was known
  double t_end_s = 0;  // GPST of the last withheld fixed epoch
  double horizontal_err_m = 0, vertical_err_m = 0, err_3d_m = 0, speed_err_m_s = 0;
  double horizontal_sigma_m = 0;  // filter 1-sigma at that epoch
};

// Per outage, the error at its last withheld fixed epoch.
std::vector<OutageResult> outage_results(const InsRun& run, std::span<const Outage> outages);

struct ErrorStats {
  int n = 0;
  double median = 0, p95 = 0, max = 0;
};
ErrorStats error_stats(std::vector<double> values);

struct OutageSweep {
  double duration_s = 0;
  std::vector<OutageResult> results;
  ErrorStats horizontal_m, err_3d_m, speed_m_s;
  // horizontal error / filter horizontal sigma: median 0.83 for a consistent filter (the
  // square root of chi^2(2)/2 for isotropic errors).
  ErrorStats normalized_horizontal;
};

// One independent run per outage: starts first_start_s, first_start_s + spacing_s, ... while
// the outage ends before last_end_s (all in s after the first IMU sample).
Result<OutageSweep> sweep_outages(std::span<const ImuRecord> imu, const std::vector<GnssEpoch>& gnss,
                                  const InsConfig& config, double duration_s, double first_start_s, double spacing_s,
                                  double last_end_s);

}  // namespace ramanbench::calibration::ins
