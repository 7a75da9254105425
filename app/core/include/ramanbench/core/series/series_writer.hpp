// One file per series, appended frame by frame: the SeriesWriter interface, its HDF5 and
// by-row CSV implementations, and readers that give back what was written.
//
// Durability. Frames are collected in memory and written as one block every `block_frames`
// frames (or when flush() is called, which the recorder does at least every flush interval);
// after each block the file is complete on disk as far as the operating system is concerned,
// so a killed process loses at most the frames of the block being collected. No fsync: a
// power cut may lose what the page cache held.
//
// HDF5 layout (serial libhdf5 1.10, the newest file format, which h5py and h5dump read):
//   /spectra       float64 [frames x pixels], chunked [block_frames x pixels], extendible
//   /raw           uint16  [frames x pixels] (when SeriesMetadata::store_raw)
//   /sequence      uint64  [frames]           acquisition sequence numbers (gaps are drops)
//   /timestamps_s  float64 [frames]           seconds since start_time_utc
//   /x             float64 [pixels], attribute `unit`
//   root attributes: format ("ramanbench-series-1"), instrument, serial, integration_ms,
//   excitation_nm and power_mw (when known), start_time_utc, software_version.
// Between blocks the library holds no unwritten state (block write, then H5Fflush). The file
// is written in SWMR mode, whose ordered metadata writes let a SIGKILL at any point, even
// inside a block write, leave a file that opens with every earlier block. Such a file keeps
// the "open for writing" mark: h5py opens it with swmr=True, or after `h5clear -s`
// (docs/files.md, "Series files after a kill").
//
// CSV layout: `# RamanBench series`, `# key: value` lines (format, instrument, serial,
// integration_ms, excitation_nm, power_mw, start_time_utc, software_version, pixels, x_unit),
// the column row `seq,t_s,X0,X1,...` where Xi are the x values, then one row per frame:
// seq, t_s, counts... in shortest round-trip form. pandas: `pd.read_csv(p, comment="#")`.
// A last line without its newline is a row cut by a crash: readers ignore it and resume
// truncates it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ramanbench/core/series/series_types.hpp"

namespace ramanbench::core::series {

// What a resumed file already held when its writer opened it.
struct SeriesContinuation {
  std::uint64_t frames = 0;    // complete frames kept from the earlier run(s)
  std::uint64_t rows_cut = 0;  // incomplete rows a crash left after them, removed
  std::string start_time_utc;  // the file's own: timestamps go on counting from it
  double last_t_s = 0;         // timestamp of the last frame kept (0 when none)
};

class SeriesWriter {
 public:
  virtual ~SeriesWriter() = default;
  // Takes one frame (copied). Errors name the file: invalid frame size, I/O (disk full,
  // file too large). After an error the writer is failed and every later call repeats it.
  virtual Result<void> append(const SeriesFrameView& frame) = 0;
  // Writes the collected frames and makes the file consistent on disk.
  virtual Result<void> flush() = 0;
  // flush() and close the file. Idempotent; the destructor closes without reporting.
  virtual Result<void> close() = 0;

  [[nodiscard]] virtual const std::filesystem::path& path() const = 0;
  [[nodiscard]] virtual std::uint64_t frames_written() const = 0;  // flushed to the file
  [[nodiscard]] virtual std::uint64_t bytes_written() const = 0;   // file size after the last flush
  [[nodiscard]] virtual std::uint64_t pending_frames() const = 0;  // collected, not yet written
  // Sequence number the next frame should carry (0, or one past the last row on resume).
  [[nodiscard]] virtual std::uint64_t next_sequence() const = 0;
  // Set when the writer continued an existing file; frames_written() counts this writer's only.
  [[nodiscard]] virtual const std::optional<SeriesContinuation>& continuation() const = 0;
};

struct SeriesWriterOptions {
  std::size_t block_frames = 64;  // frames per write (and HDF5 chunk rows)
  // An existing file is continued after its last complete frame: CSV cuts a partial last line;
  // HDF5 cuts rows beyond the shortest dataset and rows whose sequence number does not follow
  // (what a kill during a block write can leave). The file must describe the same series
  // (pixels, x axis and unit, integration, serial, raw counts); otherwise, or when the file is
  // not a readable series, the error names the file and says why. A missing file is created.
  bool resume = false;
};

// Create the file (it must not exist, except for a resume) and write the metadata.
// Errors (folder missing or not writable, file exists) come before any frame is taken.
Result<std::unique_ptr<SeriesWriter>> open_hdf5_series_writer(const std::filesystem::path& path,
                                                              const SeriesMetadata& meta,
                                                              const SeriesWriterOptions& options = {});
Result<std::unique_ptr<SeriesWriter>> open_csv_series_writer(const std::filesystem::path& path,
                                                             const SeriesMetadata& meta,
                                                             const SeriesWriterOptions& options = {});
Result<std::unique_ptr<SeriesWriter>> open_series_writer(SeriesFormat format, const std::filesystem::path& path,
                                                         const SeriesMetadata& meta,
                                                         const SeriesWriterOptions& options = {});

// What a series file holds. counts is row-major [frames x pixels]; raw likewise or empty.
struct SeriesContents {
  SeriesMetadata meta;
  std::vector<std::uint64_t> seq;
  std::vector<double> t_s;
  std::vector<double> counts;
  std::vector<std::uint16_t> raw;
  bool cut_last_line = false;  // CSV: a partial last row was ignored
  [[nodiscard]] std::size_t frames() const { return seq.size(); }
};

Result<SeriesContents> read_hdf5_series(const std::filesystem::path& path);
Result<SeriesContents> read_csv_series(const std::filesystem::path& path);
Result<SeriesContents> read_series(const std::filesystem::path& path);  // by extension

}  // namespace ramanbench::core::series
