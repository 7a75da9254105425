// A file descriptor with the few POSIX calls the series writers need; every error is a
// one-line Error naming the file and the system's reason (ENOSPC, EFBIG, EACCES, ...).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "ramanbench/base/error.hpp"

namespace ramanbench::core::series {

class PosixFile {
 public:
  PosixFile() = default;
  ~PosixFile();
  PosixFile(PosixFile&& o) noexcept;
  PosixFile& operator=(PosixFile&& o) noexcept;
  PosixFile(const PosixFile&) = delete;
  PosixFile& operator=(const PosixFile&) = delete;

  static Result<PosixFile> create_new(const std::filesystem::path& path);     // O_EXCL
  static Result<PosixFile> open_existing(const std::filesystem::path& path);  // read + write

  Result<void> write_all(std::string_view data);
  Result<void> truncate(std::uint64_t size);
  Result<std::uint64_t> seek_end();
  Result<void> close();
  [[nodiscard]] bool is_open() const { return fd_ >= 0; }

 private:
  PosixFile(int fd, std::filesystem::path path) : fd_(fd), path_(std::move(path)) {}
  int fd_ = -1;
  std::filesystem::path path_;
};

// "PATH: WHAT: strerror(errno)"
Error errno_error(const std::filesystem::path& path, std::string_view what, int err);

}  // namespace ramanbench::core::series
