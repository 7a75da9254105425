// Trajectory CSV formatting (see ins_trajectory_csv.hpp). Digits: 4 decimals of time (0.1 ms),
// 10 significant digits elsewhere, 12 decimals of lat/lon in rad (0.006 mm).
#include "ramanbench/calibration/ins/ins_trajectory_csv.hpp"

#include <fmt/format.h>
#include <iterator>

namespace ramanbench::calibration::ins {

std::string format_trajectory_csv(std::span<const TrajectoryRow> rows) {
  fmt::memory_buffer out;
  out.reserve(rows.size() * 330 + 256);
  fmt::format_to(std::back_inserter(out), "{}\n", k_trajectory_header);
  auto v3 = [&](const Eigen::Vector3d& v) {
    fmt::format_to(std::back_inserter(out), ",{:.10g},{:.10g},{:.10g}", v.x(), v.y(), v.z());
  };
  for (const TrajectoryRow& r : rows) {
    fmt::format_to(std::back_inserter(out), "{:.4f}", r.t_s);
    v3(r.omega_b_rad_s);
    v3(r.f_b_m_s2);
    v3(r.euler_rad);
    fmt::format_to(std::back_inserter(out), ",{:.12f},{:.12f},{:.4f}", r.lat_rad, r.lon_rad, r.h_m);
    v3(r.v_ned_m_s);
    v3(r.gyro_bias_rad_s);
    v3(r.accel_bias_m_s2);
    v3(r.gyro_bias_sigma_rad_s);
    v3(r.accel_bias_sigma_m_s2);
    out.push_back('\n');
  }
  return fmt::to_string(out);
}

}  // namespace ramanbench::calibration::ins
