// `key = value` reader for InsConfig (see ins_config.hpp).
#include "ramanbench/calibration/ins/ins_config.hpp"
#include "ramanbench/base/text.hpp"

#include <charconv>
#include <cmath>
#include <fmt/core.h>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace ramanbench::calibration::ins {
namespace {

using base::trim;

bool parse_number(std::string_view s, double& v) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(v);
}

bool parse_vector(std::string_view s, Eigen::Vector3d& v) {
  s = trim(s);
  if (s.size() < 2 || s.front() != '[' || s.back() != ']') return false;
  s = s.substr(1, s.size() - 2);
  for (int i = 0; i < 3; ++i) {
    const auto comma = s.find(',');
    if ((i < 2) != (comma != std::string_view::npos)) return false;
    if (!parse_number(i < 2 ? s.substr(0, comma) : s, v[i])) return false;
    if (i < 2) s = s.substr(comma + 1);
  }
  return true;
}

}  // namespace

Result<InsConfig> parse_ins_config(std::string_view text, std::string_view name, InsConfig c) {
  std::map<std::string, double*, std::less<>> numbers{
      {"imu_time_offset_s", &c.imu_time_offset_s},
      {"arw_rad_per_sqrt_s", &c.noise.arw_rad_per_sqrt_s},
      {"vrw_m_s_per_sqrt_s", &c.noise.vrw_m_s_per_sqrt_s},
      {"gyro_bias_sigma_rad_s", &c.noise.gyro_bias_sigma_rad_s},
      {"accel_bias_sigma_m_s2", &c.noise.accel_bias_sigma_m_s2},
      {"gyro_bias_tau_s", &c.noise.gyro_bias_tau_s},
      {"accel_bias_tau_s", &c.noise.accel_bias_tau_s},
      {"init_roll_pitch_sigma_deg", &c.init_roll_pitch_sigma_deg},
      {"init_yaw_sigma_deg", &c.init_yaw_sigma_deg},
      {"init_gyro_bias_sigma_rad_s", &c.init_gyro_bias_sigma_rad_s},
      {"init_accel_bias_sigma_m_s2", &c.init_accel_bias_sigma_m_s2},
      {"gnss_pos_sigma_floor_m", &c.gnss_pos_sigma_floor_m},
      {"gnss_vel_sigma_floor_m_s", &c.gnss_vel_sigma_floor_m_s},
      {"float_pos_sigma_m", &c.float_pos_sigma_m},
      {"nis_gate", &c.nis_gate},
      {"nhc_sigma_m_s", &c.nhc_sigma_m_s},
      {"nhc_interval_s", &c.nhc_interval_s},
      {"static_speed_m_s", &c.static_speed_m_s},
      {"heading_speed_m_s", &c.heading_speed_m_s},
      {"min_static_s", &c.min_static_s},
      {"max_imu_gap_s", &c.max_imu_gap_s},
      {"gyro_scale_sigma", &c.noise.gyro_scale_sigma},
      {"accel_scale_sigma", &c.noise.accel_scale_sigma},
      {"scale_tau_s", &c.noise.scale_tau_s},
      {"init_gyro_scale_sigma", &c.init_gyro_scale_sigma},
      {"init_accel_scale_sigma", &c.init_accel_scale_sigma},
  };
  std::map<std::string, Eigen::Vector3d*, std::less<>> vectors{
      {"mount_euler_deg", &c.mount_euler_deg},
      {"imu_lever_m", &c.imu_lever_m},
      {"antenna_lever_m", &c.antenna_lever_m},
  };
  std::map<std::string, bool*, std::less<>> flags{
      {"use_gnss_velocity", &c.use_gnss_velocity},
      {"use_float_fixes", &c.use_float_fixes},
      {"scale_factors", &c.scale_factors},
  };
  for (const auto& numbered : base::split_lines(text)) {
    std::string_view line = numbered.text;
    const int line_no = static_cast<int>(numbered.number);
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    line = trim(line);
    if (line.empty()) continue;
    const auto eq = line.find('=');
    auto bad = [&](const std::string& what) {
      return fail(Errc::parse_error, fmt::format("{}:{}: {}", name, line_no, what));
    };
    if (eq == std::string_view::npos) return bad("expected 'key = value'");
    const std::string_view key = trim(line.substr(0, eq));
    const std::string_view value = trim(line.substr(eq + 1));
    if (auto it = numbers.find(key); it != numbers.end()) {
      if (!parse_number(value, *it->second)) return bad(fmt::format("{}: expected a number", key));
    } else if (auto iv = vectors.find(key); iv != vectors.end()) {
      if (!parse_vector(value, *iv->second)) return bad(fmt::format("{}: expected [x, y, z]", key));
    } else if (auto ib = flags.find(key); ib != flags.end()) {
      if (value != "true" && value != "false") return bad(fmt::format("{}: expected true or false", key));
      *ib->second = value == "true";
    } else {
      return bad(fmt::format("unknown key '{}'", key));
    }
  }
  const bool positive = c.noise.arw_rad_per_sqrt_s > 0 && c.noise.vrw_m_s_per_sqrt_s > 0 &&
                        c.noise.gyro_bias_sigma_rad_s > 0 && c.noise.accel_bias_sigma_m_s2 > 0 &&
                        c.noise.gyro_bias_tau_s > 0 && c.noise.accel_bias_tau_s > 0 && c.max_imu_gap_s > 0 &&
                        c.heading_speed_m_s > c.static_speed_m_s && c.gnss_pos_sigma_floor_m > 0 &&
                        c.gnss_vel_sigma_floor_m_s > 0 && c.nhc_sigma_m_s >= 0 && c.nhc_interval_s > 0 &&
                        c.noise.gyro_scale_sigma > 0 && c.noise.accel_scale_sigma > 0 && c.noise.scale_tau_s > 0 &&
                        c.init_gyro_scale_sigma > 0 && c.init_accel_scale_sigma > 0;
  if (!positive)
    return fail(Errc::invalid_argument, fmt::format("{}: noise, time constants, sigma floors and gaps must be > 0, "
                                                    "heading_speed_m_s > static_speed_m_s",
                                                    name));
  return c;
}

}  // namespace ramanbench::calibration::ins
