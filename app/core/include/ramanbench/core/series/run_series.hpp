// High-rate series acquisition: drives one Spectrometer as fast as its integration allows and
// records every frame through a SeriesRecorder into one file. The batch runner calls this for
// plan steps in series mode; `ramanbench acquire` reaches it through the plan.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <stop_token>
#include <string>

#include "ramanbench/core/series/series_recorder.hpp"
#include "ramanbench/core/series/series_types.hpp"
#include "ramanbench/instruments/spectrometer.hpp"

namespace ramanbench::core::series {

struct SeriesOptions {
  std::optional<std::uint64_t> frames{};                // stop once the file holds this many frames, and/or
  std::optional<std::chrono::milliseconds> duration{};  // after this long (steady clock); one is required
  std::chrono::microseconds integration{1000};          // set on the device before the first frame
  std::filesystem::path out{};                          // the series file (must not exist unless writer.resume)
  std::optional<SeriesFormat> format{};                 // default: from out's extension
  std::optional<double> excitation_nm{};                // metadata; default: the device's own
  std::optional<double> power_mw{};                     // metadata (the laser is driven elsewhere)
  instruments::AcquireOptions acquire{};
  SeriesWriterOptions writer{};
  SeriesRecorderOptions recorder{};
  // Called after every frame on the acquiring thread (keep it cheap): the batch runner renews
  // the laser's application lease and checks that the laser still emits. An error ends the
  // series like a device fault: what was taken is kept and the error says why.
  std::function<Result<void>()> on_frame{};
};

struct SeriesReport {
  std::filesystem::path path;
  SeriesStats stats;        // stats.overflowed(): frames were dropped (see dropped_ranges)
  std::string stop_reason;  // "frames", "duration" or "cancelled"
  std::chrono::nanoseconds elapsed{0};
  std::optional<SeriesContinuation> continued{};  // the file was resumed (writer.resume)
};

// Sets the integration, opens the file (errors here come before any exposure: bad options,
// folder not writable, file exists), then acquires until `frames`, `duration` or `stop`.
// A device fault (unplugged, timeout) or a writer fault (disk full) ends the series: every
// frame already taken is flushed, and the error says why, names the file and how many frames
// it keeps. Dropped frames are not an error: they are reported in the stats. With
// writer.resume an existing file is continued (series_writer.hpp): `frames` counts the frames
// it already holds, `duration` this run only, and sequence numbers and timestamps go on from
// the file's last frame.
Result<SeriesReport> run_series(instruments::Spectrometer& spectrometer, const SeriesOptions& options,
                                std::stop_token stop = {});

}  // namespace ramanbench::core::series
