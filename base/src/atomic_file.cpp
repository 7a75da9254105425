// write_file_atomic: temporary file + fsync + rename + fsync of the folder, with the rules of
// atomic_file.hpp for what it writes over.
#include "ramanbench/base/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <vector>

namespace ramanbench {
namespace {

std::string errno_text(int err) { return std::strerror(err); }

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// The file a path finally names: symlinks followed (relative ones against their own folder),
// the last component allowed not to exist yet.
std::filesystem::path final_target(std::filesystem::path p) {
  std::error_code ec;
  for (int hops = 0; hops < 40 && std::filesystem::is_symlink(p, ec); ++hops) {
    const auto link = std::filesystem::read_symlink(p, ec);
    if (ec) break;
    p = link.is_absolute() ? link : p.parent_path() / link;
  }
  return p;
}

bool process_running(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

}  // namespace

Result<void> write_all(int fd, std::string_view content, const std::filesystem::path& path) {
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail(Errc::io_error, fmt::format("{}: write failed: {}", path.string(), errno_text(errno)));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return {};
}

std::filesystem::path temp_path_for(const std::filesystem::path& target) {
  static thread_local std::mt19937 rng{std::random_device{}()};
  const std::filesystem::path dir = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  return dir / fmt::format(".{}.tmp-{}-{:08x}", target.filename().string(), static_cast<long>(::getpid()), rng());
}

long temp_name_pid(std::string_view name) {
  if (name.size() < 8 || name.front() != '.') return 0;
  const auto at = name.rfind(".tmp-");
  if (at == std::string_view::npos) return 0;
  const auto rest = name.substr(at + 5);
  const auto dash = rest.find('-');
  if (dash == 0 || dash == std::string_view::npos || rest.size() - dash != 9) return 0;
  long pid = 0;
  for (char c : rest.substr(0, dash)) {
    if (c < '0' || c > '9' || pid > 1'000'000'000) return 0;
    pid = pid * 10 + (c - '0');
  }
  for (char c : rest.substr(dash + 1))
    if (!std::isxdigit(static_cast<unsigned char>(c))) return 0;
  return pid;
}

bool is_temp_name(std::string_view name) { return temp_name_pid(name) > 0; }

namespace {

// The temporaries dead writers left in a folder, by target name, listed once per process and
// folder: a write must not read the whole folder each time (process writes thousands of files
// into one). A writer that dies after the listing leaves its temporary to the next process.
std::vector<std::filesystem::path> take_stale_temps(const std::filesystem::path& target) {
  namespace fs = std::filesystem;
  static std::mutex mutex;
  static std::map<fs::path, std::map<std::string, std::vector<fs::path>>> listed;
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::lock_guard lock(mutex);
  auto [it, fresh] = listed.try_emplace(dir);
  if (fresh) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string name = e.path().filename().string();
      const long pid = temp_name_pid(name);
      if (pid <= 0 || process_running(pid)) continue;
      // ".NAME.tmp-PID-RANDOM" belongs to NAME
      it->second[name.substr(1, name.rfind(".tmp-") - 1)].push_back(e.path());
    }
  }
  auto found = it->second.find(target.filename().string());
  if (found == it->second.end()) return {};
  auto paths = std::move(found->second);
  it->second.erase(found);
  return paths;
}

}  // namespace

std::size_t remove_stale_temps(const std::filesystem::path& target) {
  std::size_t removed = 0;
  std::error_code ec;
  for (const auto& p : take_stale_temps(target))
    if (std::filesystem::remove(p, ec)) ++removed;
  return removed;
}

Result<void> write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  namespace fs = std::filesystem;
  if (path == "-") return write_all(STDOUT_FILENO, content, "standard output");
  const fs::path target = final_target(path);
  struct stat st {};
  const bool exists = ::stat(target.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) return fail(Errc::io_error, fmt::format("{}: is a folder", path.string()));
  if (exists && !S_ISREG(st.st_mode)) {
    // A device, FIFO or socket: written through; renaming over it would replace it.
    Fd f;
    f.fd = ::open(target.c_str(), O_WRONLY | O_CLOEXEC);
    if (f.fd < 0) return fail(Errc::io_error, fmt::format("{}: cannot open: {}", path.string(), errno_text(errno)));
    return write_all(f.fd, content, path);
  }
  remove_stale_temps(target);
  const fs::path tmp = temp_path_for(target);
  const fs::path dir = tmp.parent_path();
  Fd f;
  f.fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (f.fd < 0) return fail(Errc::io_error, fmt::format("{}: cannot create: {}", path.string(), errno_text(errno)));
  if (exists) {
    // The replaced file keeps its mode, and its owner where this process may give it.
    (void)::fchmod(f.fd, st.st_mode & 07777);
    if (st.st_uid != ::geteuid() || st.st_gid != ::getegid()) (void)::fchown(f.fd, st.st_uid, st.st_gid);
  }
  if (auto w = write_all(f.fd, content, path); !w) {
    ::unlink(tmp.c_str());
    return w;
  }
  if (::fsync(f.fd) != 0 || ::close(f.fd) != 0) {
    const int err = errno;
    f.fd = -1;
    ::unlink(tmp.c_str());
    return fail(Errc::io_error, fmt::format("{}: flush failed: {}", path.string(), errno_text(err)));
  }
  f.fd = -1;
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return fail(Errc::io_error, fmt::format("{}: rename failed: {}", path.string(), errno_text(err)));
  }
  // Make the rename itself durable.
  Fd d;
  d.fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (d.fd >= 0) ::fsync(d.fd);
  return {};
}

Result<std::string> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
      return fail(Errc::not_found, fmt::format("{}: no such file", path.string()));
    return fail(Errc::io_error, fmt::format("{}: cannot open: {}", path.string(), errno_text(errno)));
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return fail(Errc::io_error, fmt::format("{}: read failed", path.string()));
  return std::move(ss).str();
}

}  // namespace ramanbench
