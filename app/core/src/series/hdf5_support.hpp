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

#include "ramanbench/spectra/error.hpp"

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

// "PATH: WHAT: <the system's or the library's reason>", from the current error stack.
Error error(const std::filesystem::path& path, std::string_view what, Errc code = Errc::io_error);

}  // namespace ramanbench::core::series::h5
