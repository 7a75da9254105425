// Temporary file + rename per file, one syncfs per spectrum.
#include "step_files.hpp"

#include "ramanbench/base/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fmt/format.h>

namespace ramanbench::core::batch {

Result<void> StepFiles::put(const std::string& name, std::string_view content) {
  const auto target = dir_ / name;
  const auto tmp = temp_path_for(target);  // .NAME.tmp-PID-RANDOM, as every writer names them
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return fail(Errc::io_error, fmt::format("{}: cannot create: {}", target.string(), std::strerror(errno)));
  if (auto w = write_all(fd, content, target); !w) {
    ::close(fd);
    ::unlink(tmp.c_str());
    return w;
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return fail(Errc::io_error, fmt::format("{}: write failed: {}", target.string(), std::strerror(err)));
  }
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return fail(Errc::io_error, fmt::format("{}: rename failed: {}", target.string(), std::strerror(err)));
  }
  names_.push_back(name);
  return {};
}

Result<void> StepFiles::flush() {
  const int d = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (d < 0)
    return fail(Errc::io_error, fmt::format("{}: cannot open the folder: {}", dir_.string(), std::strerror(errno)));
  const int rc = ::syncfs(d);
  const int err = errno;
  ::close(d);
  if (rc != 0) return fail(Errc::io_error, fmt::format("{}: flush failed: {}", dir_.string(), std::strerror(err)));
  return {};
}

std::vector<std::filesystem::path> leftover_temp_files(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.is_regular_file(ec) && is_temp_name(e.path().filename().string())) out.push_back(e.path());
  return out;
}

}  // namespace ramanbench::core::batch
