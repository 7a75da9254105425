// Thin helpers over the HDF5 C API for the series writer and reader: owned ids, the one
// process-wide lock (Debian's serial libhdf5 is not thread-safe, so every call holds it),
// and the error stack turned into one line naming the file.
#pragma once

#include <hdf5.h>

#include <array>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>
#include <cstdint>

#include "ramanbench/base/error.hpp"

namespace ramanbench::core::series::h5 {

std::mutex& library_mutex();

// Held around every sequence of HDF5 calls; also stops the library printing its error stack.
class LibraryLock {
 public:
  LibraryLock();

 private:
  std::lock_guard<std::mutex> lock_;
};

// An owned hid_t, closed with the H5*close that matches its kind.
class Id {
 public:
  Id() = default;
  explicit Id(hid_t id) : id_(id) {}
  ~Id() { reset(); }
  Id(Id&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)) {}
  Id& operator=(Id&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  [[nodiscard]] hid_t get() const { return id_; }
  [[nodiscard]] bool valid() const { return id_ >= 0; }
  herr_t reset();

 private:
  hid_t id_ = H5I_INVALID_HID;
};

// Root or dataset attributes as the writer stores them (UTF-8 variable strings, float64).
std::optional<std::string> read_string_attr(hid_t obj, const char* name);
std::optional<double> read_double_attr(hid_t obj, const char* name);
// Dimensions of a dataset (rank 1 or 2; a missing second dimension is 1).
std::optional<std::array<hsize_t, 2>> dims_of(hid_t dataset);

// File access for series files: the newest file format, which single-writer/multiple-reader
// (SWMR) mode needs. SWMR orders the metadata writes of each flush (a chunk index before the
// object header naming it), so a writer killed at any point leaves a file that opens and holds
// its complete rows. Such a file keeps the superblock's "open for writing" mark: it opens for
// SWMR reading, or for writing with `clear_status_flags` (what `h5clear -s` does).
Id series_fapl(bool clear_status_flags = false);

// Opens a series file for reading: plainly, or, when a writer was killed before it closed the
// file (`*unclosed` is then set), for SWMR reading.
Id open_for_reading(const std::filesystem::path& path, bool* unclosed = nullptr);

// Rows [0, rows) of a rank-1 or rank-2 dataset of `cols` columns into `out`.
bool read_rows(hid_t dataset, hid_t mem_type, hsize_t rows, hsize_t cols, void* out);

// How many leading rows are complete frames. Rows a kill left unwritten read as the fill
// value 0, so a row whose sequence number does not rise, or whose time is not finite or
// goes back, marks where the complete frames end.
std::size_t complete_rows(const std::vector<std::uint64_t>& seq, const std::vector<double>& t_s);

// "PATH: WHAT: <the system's or the library's reason>", from the current error stack.
Error error(const std::filesystem::path& path, std::string_view what, Errc code = Errc::io_error);

}  // namespace ramanbench::core::series::h5
