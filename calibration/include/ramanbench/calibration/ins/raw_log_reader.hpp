// Readers for the original drive 0708 logs in shared/data/ins/rtklibexplorer_drive0708/raw:
// gzip files (zlib), the RTKLIB demo5 time-tag file, the IMU csv `ax,ay,az,gx,gy,gz,tick`
// (g, deg/s, millisecond counter) and the gzipped RTKLIB .pos. Conversion as the data README
// documents: t = GPST start + (tick - tick0)/1000 * stretch, the stretch making the IMU
// counter span the tag file's duration; g0 = 9.80665 m/s^2; deg/s -> rad/s. Axes stay the
// IMU's (the mounting rotation is applied by the filter, as for the converted excerpt).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/calibration/ins/gnss_pos_reader.hpp"
#include "ramanbench/calibration/ins/imu_text_reader.hpp"
#include "ramanbench/base/error.hpp"

namespace ramanbench::calibration::ins {

// The whole decompressed content of a gzip file. A file that is not gzip, is corrupt or ends
// inside the stream is an error naming the file.
Result<std::string> read_gzip_file(const std::filesystem::path& path);
// True when the file starts with the gzip magic bytes (1f 8b).
bool is_gzip_file(const std::filesystem::path& path);

struct TimeTagPair {
  std::uint32_t tick_ms = 0;   // receiver milliseconds since the start of the log
  std::uint32_t byte_pos = 0;  // position in the logged stream (counts CRLF line ends)
};

struct TimeTag {
  std::uint32_t tick_f = 0;
  double start_gpst_s = 0;  // GPST start of the log, seconds since 1970-01-01 on the GPST calendar
  std::vector<TimeTagPair> pairs;
  [[nodiscard]] double duration_s() const { return pairs.empty() ? 0.0 : 1e-3 * pairs.back().tick_ms; }
};

// The RTKLIB demo5 tag layout: 60-byte header starting "TIMETAG", uint32 tick_f, uint32
// time, double sec (little endian), then (uint32 tick_ms, uint32 byte_pos) pairs.
Result<TimeTag> parse_time_tag(std::string_view bytes, std::string_view name);

struct RawImuLog {
  std::vector<ImuRecord> records;  // t_s = GPS second of week, IMU axes, rad/s and m/s^2
  double stretch = 1;              // applied to the IMU millisecond counter
  int gps_week = 0;
  double start_gpst_s = 0;
};

inline constexpr double k_drive0708_g0_m_s2 = 9.80665;  // the source project's g -> m/s^2 factor

// Converts parsed csv text with its tag. `name` appears in messages ("name:line: ...").
Result<RawImuLog> convert_raw_imu(std::string_view csv_text, const TimeTag& tag, std::string_view name);

// `IMU.csv.gz` with `IMU.csv.tag.gz` beside it.
Result<RawImuLog> read_raw_imu(const std::filesystem::path& csv_gz);
std::filesystem::path time_tag_path_for(const std::filesystem::path& csv_gz);

// A gzipped RTKLIB .pos (same content rules as read_rtklib_pos).
Result<std::vector<GnssEpoch>> read_rtklib_pos_gz(const std::filesystem::path& pos_gz);

}  // namespace ramanbench::calibration::ins
