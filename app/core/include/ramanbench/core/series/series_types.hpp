// The values a high-rate series is made of: per-series metadata, one frame as the recorder
// hands it to a writer, the file formats, and the recorder's counters.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::core::series {

// Written once per series: HDF5 root attributes and the /x dataset, or the CSV header.
struct SeriesMetadata {
  std::string instrument;  // "Ocean Optics USB2000+"
  std::string serial;
  double integration_ms = 0;
  std::optional<double> excitation_nm;
  std::optional<double> power_mw;
  std::string start_time_utc;    // ISO 8601, "2026-12-14T22:31:05.123Z"
  std::string software_version;  // k_software when left empty
  std::vector<double> x;         // one value per pixel
  std::string x_unit = "nm";     // unit of x ("nm", "cm-1", "pixel")
  bool store_raw = true;         // HDF5: also keep the raw uint16 counts in /raw

  [[nodiscard]] std::size_t pixel_count() const { return x.size(); }
};

// One frame on its way to disk. `raw` is empty or has pixel_count values; `counts` always has
// pixel_count values (the averaged, corrected spectrum the driver returned).
struct SeriesFrameView {
  std::uint64_t seq = 0;  // 0-based, in acquisition order; gaps are drops
  double t_s = 0;         // seconds since the series started (host steady clock)
  std::span<const std::uint16_t> raw;
  std::span<const double> counts;
};

enum class SeriesFormat { hdf5, csv };

// ".h5"/".hdf5" -> hdf5, ".csv" -> csv; anything else is an error naming the path.
Result<SeriesFormat> series_format_from_path(const std::filesystem::path& path);

// Counters of one recording. Dropped frames are kept as inclusive ranges of sequence numbers.
struct SeriesStats {
  std::uint64_t frames_acquired = 0;  // pushed by the producer, written or dropped
  std::uint64_t frames_written = 0;   // handed to the writer and flushed to the file
  std::uint64_t frames_dropped = 0;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> dropped_ranges;  // [first, last]
  std::size_t max_ring_fill = 0;                                        // most frames waiting at once
  std::size_t ring_capacity = 0;
  std::uint64_t bytes_written = 0;  // size of the file as last flushed
  [[nodiscard]] bool overflowed() const { return frames_dropped > 0; }
};

// Every dropped sequence number, expanded from the ranges (tests and reports).
std::vector<std::uint64_t> dropped_sequence_numbers(const SeriesStats& stats);

}  // namespace ramanbench::core::series
