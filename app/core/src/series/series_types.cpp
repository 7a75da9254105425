// Small helpers of the series value types: format by extension, dropped sequence numbers,
// and the by-format dispatch of writers and readers.
#include "ramanbench/core/series/series_types.hpp"
#include "ramanbench/core/series/series_writer.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>

namespace ramanbench::core::series {

Result<SeriesFormat> series_format_from_path(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".h5" || ext == ".hdf5") return SeriesFormat::hdf5;
  if (ext == ".csv") return SeriesFormat::csv;
  return fail(Errc::invalid_argument,
              fmt::format("{}: unknown series format '{}' (use .h5, .hdf5 or .csv)", path.string(), ext));
}

std::vector<std::uint64_t> dropped_sequence_numbers(const SeriesStats& stats) {
  std::vector<std::uint64_t> out;
  out.reserve(stats.frames_dropped);
  for (const auto& [first, last] : stats.dropped_ranges)
    for (std::uint64_t s = first; s <= last; ++s) out.push_back(s);
  return out;
}

Result<SeriesContents> read_series(const std::filesystem::path& path) {
  auto f = series_format_from_path(path);
  if (!f) return tl::unexpected(f.error());
  return *f == SeriesFormat::hdf5 ? read_hdf5_series(path) : read_csv_series(path);
}

Result<std::unique_ptr<SeriesWriter>> open_series_writer(SeriesFormat format, const std::filesystem::path& path,
                                                         const SeriesMetadata& meta,
                                                         const SeriesWriterOptions& options) {
  return format == SeriesFormat::hdf5 ? open_hdf5_series_writer(path, meta, options)
                                      : open_csv_series_writer(path, meta, options);
}

}  // namespace ramanbench::core::series
