// check_same_series (series_continuation.hpp).
#include "series_continuation.hpp"

#include <fmt/core.h>

#include <cmath>
#include <cstring>

namespace ramanbench::core::series {

Result<void> check_same_series(const std::filesystem::path& path, const SeriesMetadata& in_file,
                               const SeriesMetadata& now, bool compare_raw) {
  auto refuse = [&](const std::string& why) {
    return fail(Errc::invalid_argument,
                fmt::format("{}: cannot continue the series: {}{}", path.string(), why, k_continue_hint));
  };
  if (in_file.x.size() != now.x.size())
    return refuse(fmt::format("the file has {} pixels, the device {}", in_file.x.size(), now.x.size()));
  for (std::size_t i = 0; i < now.x.size(); ++i)
    if (std::memcmp(&in_file.x[i], &now.x[i], sizeof(double)) != 0)
      return refuse(fmt::format("the x axis differs from the device's at pixel {} ({} in the file, {} now)", i,
                                in_file.x[i], now.x[i]));
  if (in_file.x_unit != now.x_unit)
    return refuse(fmt::format("x is in {} in the file, in {} now", in_file.x_unit, now.x_unit));
  if (std::abs(in_file.integration_ms - now.integration_ms) > 1e-9 * std::max(1.0, std::abs(now.integration_ms)))
    return refuse(
        fmt::format("the file's integration is {} ms, this run's {} ms", in_file.integration_ms, now.integration_ms));
  if (!in_file.serial.empty() && !now.serial.empty() && in_file.serial != now.serial)
    return refuse(
        fmt::format("the file was recorded by serial {}, the device now is serial {}", in_file.serial, now.serial));
  if (compare_raw && in_file.store_raw != now.store_raw)
    return refuse(in_file.store_raw ? "the file keeps raw counts and this run does not"
                                    : "the file has no raw counts and this run keeps them");
  return {};
}

}  // namespace ramanbench::core::series
