// Shared by the series tests: known frames (values chosen so that any loss of precision or
// a shifted row shows), metadata, and running a piece of a test in a child process (for
// resource limits, dropped privileges and SIGKILL).
#pragma once

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ramanbench/core/series/series_types.hpp"

namespace ramanbench::core::series::test {

struct KnownFrame {
  std::uint64_t seq = 0;
  double t_s = 0;
  std::vector<std::uint16_t> raw;
  std::vector<double> counts;
  [[nodiscard]] SeriesFrameView view() const { return {seq, t_s, raw, counts}; }
};

inline KnownFrame known_frame(std::uint64_t seq, std::size_t pixels) {
  KnownFrame f;
  f.seq = seq;
  f.t_s = static_cast<double>(seq) * 1.0e-3 + 1.0 / 3.0;
  f.raw.resize(pixels);
  f.counts.resize(pixels);
  for (std::size_t p = 0; p < pixels; ++p) {
    f.raw[p] = static_cast<std::uint16_t>((seq * 31 + p * 7) % 65536);
    // Values that need all 17 digits, a negative zero, tiny and huge magnitudes.
    double v = static_cast<double>(seq) * 1000.0 + static_cast<double>(p) + std::sqrt(2.0) / static_cast<double>(p + 3);
    if (p == 1) v = -0.0;
    if (p == 2) v = 1e-300 * static_cast<double>(seq + 1);
    if (p == 3) v = -1.7976931348623157e308;
    f.counts[p] = v;
  }
  return f;
}

inline SeriesMetadata known_metadata(std::size_t pixels) {
  SeriesMetadata m;
  m.instrument = "simulated Ocean Optics USB2000+";
  m.serial = "SIM-0042";
  m.integration_ms = 1.25;
  m.excitation_nm = 785.0;
  m.power_mw = 99.5;
  m.start_time_utc = "2026-12-14T22:31:05.123Z";
  m.software_version = "RamanBench test";
  m.x.resize(pixels);
  for (std::size_t p = 0; p < pixels; ++p) m.x[p] = 339.5 + 0.3712345678901234 * static_cast<double>(p);
  m.x_unit = "nm";
  return m;
}

// Runs `body` in a forked child and returns its exit code (128 + signal if it was killed).
// The child never returns into the test framework.
inline int run_in_child(const std::function<int()>& body) {
  const pid_t pid = fork();
  if (pid == 0) _exit(body());
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

// As run_in_child, and what the child wrote to `fd` (its messages for the parent to check).
inline std::pair<int, std::string> run_in_child_capture(const std::function<int(int fd)>& body) {
  int fds[2];
  if (pipe(fds) != 0) return {-1, "pipe failed"};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    const int rc = body(fds[1]);
    close(fds[1]);
    _exit(rc);
  }
  close(fds[1]);
  std::string out;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status)) return {WEXITSTATUS(status), out};
  if (WIFSIGNALED(status)) return {128 + WTERMSIG(status), out};
  return {-1, out};
}

inline void write_to(int fd, const std::string& text) {
  std::string_view rest(text);
  while (!rest.empty()) {
    const ssize_t n = write(fd, rest.data(), rest.size());
    if (n <= 0) return;
    rest.remove_prefix(static_cast<std::size_t>(n));
  }
}

}  // namespace ramanbench::core::series::test
