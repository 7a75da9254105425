// The by-row CSV series layout shared by its writer and reader (series_writer.hpp).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/core/series/series_types.hpp"

namespace ramanbench::core::series::csv {

inline constexpr std::string_view k_magic = "# RamanBench series";
inline constexpr std::string_view k_format = "ramanbench-series-1";

// Every line up to and including the column row; errors name the metadata key at fault.
Result<std::string> format_header(const std::filesystem::path& path, const SeriesMetadata& meta);

// Appends a number in shortest round-trip form.
void append_number(std::string& out, double v);
void append_number(std::string& out, std::uint64_t v);

}  // namespace ramanbench::core::series::csv
