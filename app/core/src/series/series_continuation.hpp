// Whether an existing series file may be continued by the device and settings at hand: the
// same pixels, x axis, unit, integration, serial and (HDF5) raw counts. Shared by the CSV and
// HDF5 writers' resume.
#pragma once

#include <filesystem>

#include "ramanbench/core/series/series_types.hpp"

namespace ramanbench::core::series {

// Ends every "cannot continue" error: what the user can do about it.
inline constexpr const char* k_continue_hint = " (move the file away to take the series again)";

// "PATH: cannot continue the series: the file's integration is 10 ms, this run's 20 ms (...)".
Result<void> check_same_series(const std::filesystem::path& path, const SeriesMetadata& in_file,
                               const SeriesMetadata& now, bool compare_raw);

}  // namespace ramanbench::core::series
