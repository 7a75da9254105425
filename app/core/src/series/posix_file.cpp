// POSIX file calls for the series writers (short writes and EINTR handled here).
#include "posix_file.hpp"

#include <fcntl.h>
#include <fmt/core.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace ramanbench::core::series {

Error errno_error(const std::filesystem::path& path, std::string_view what, int err) {
  return Error{Errc::io_error, fmt::format("{}: {}: {}", path.string(), what, std::strerror(err))};
}

PosixFile::~PosixFile() {
  if (fd_ >= 0) ::close(fd_);
}

PosixFile::PosixFile(PosixFile&& o) noexcept : fd_(std::exchange(o.fd_, -1)), path_(std::move(o.path_)) {}

PosixFile& PosixFile::operator=(PosixFile&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(o.fd_, -1);
    path_ = std::move(o.path_);
  }
  return *this;
}

Result<PosixFile> PosixFile::create_new(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return tl::unexpected(errno_error(path, "cannot create the series file", errno));
  return PosixFile(fd, path);
}

Result<PosixFile> PosixFile::open_existing(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return tl::unexpected(errno_error(path, "cannot open the series file to continue it", errno));
  return PosixFile(fd, path);
}

Result<void> PosixFile::write_all(std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd_, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return tl::unexpected(errno_error(path_, "write failed", errno));
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return {};
}

Result<void> PosixFile::truncate(std::uint64_t size) {
  if (::ftruncate(fd_, static_cast<off_t>(size)) != 0)
    return tl::unexpected(errno_error(path_, "truncate failed", errno));
  if (::lseek(fd_, static_cast<off_t>(size), SEEK_SET) < 0)
    return tl::unexpected(errno_error(path_, "seek failed", errno));
  return {};
}

Result<std::uint64_t> PosixFile::seek_end() {
  const off_t end = ::lseek(fd_, 0, SEEK_END);
  if (end < 0) return tl::unexpected(errno_error(path_, "seek failed", errno));
  return static_cast<std::uint64_t>(end);
}

Result<void> PosixFile::close() {
  if (fd_ < 0) return {};
  const int rc = ::close(std::exchange(fd_, -1));
  if (rc != 0) return tl::unexpected(errno_error(path_, "close failed", errno));
  return {};
}

}  // namespace ramanbench::core::series
