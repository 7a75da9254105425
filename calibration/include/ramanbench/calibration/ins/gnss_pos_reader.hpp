// Reader for RTKLIB .pos solution files: '%' header lines, then epochs with GPST time
// ("YYYY/MM/DD HH:MM:SS.SSS" or "WEEK SOW"), lat/lon (deg), ellipsoidal height, Q, ns,
// sdn/sde/sdu, sdne/sdeu/sdun, age, ratio and, when present, vn/ve/vu (vu is UP) with sdvn/sdve/sdvu.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string_view>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::calibration::ins {

struct GnssEpoch {
  double t_s = 0;  // GPS seconds of week
  double lat_rad = 0, lon_rad = 0, h_m = 0;
  int quality = 0;  // RTKLIB Q: 1 fix, 2 float, 3 sbas, 4 dgps, 5 single, 6 ppp
  Eigen::Vector3d sigma_ned_m = Eigen::Vector3d::Zero();
  bool has_velocity = false;
  Eigen::Vector3d v_ned_m_s = Eigen::Vector3d::Zero();  // down = -vu
  Eigen::Vector3d sigma_v_ned_m_s = Eigen::Vector3d::Zero();
  int line = 0;
};

Result<std::vector<GnssEpoch>> parse_rtklib_pos(std::string_view text, std::string_view name);
Result<std::vector<GnssEpoch>> read_rtklib_pos(const std::filesystem::path& path);

struct GnssOrderReport {
  int out_of_order = 0;  // epochs that came earlier than the one before them (now sorted)
  int duplicates = 0;    // epochs with the time of an earlier one (dropped, first kept)
};

// Sorts by time (stable) and drops repeated time tags, counting both.
GnssOrderReport sort_gnss_epochs(std::vector<GnssEpoch>& epochs);

}  // namespace ramanbench::calibration::ins
