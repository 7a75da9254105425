// What a SIGKILL in the middle of a series leaves: a child process records known frames as
// fast as a 100 µs exposure would give them and reports its progress through a pipe; the
// test kills it by pid at a different point each round and reads the file back. It must be
// readable and hold a contiguous prefix of the frames, bit for bit, and a resume must finish
// it with every frame exactly once.
#include <gtest/gtest.h>

#include <poll.h>
#include <signal.h>

#include <cstdlib>
#include <cstring>
#include <thread>

#include "ramanbench/core/series/series_recorder.hpp"
#include "ramanbench/test_support.hpp"
#include "series_support.hpp"

using namespace ramanbench;
using namespace ramanbench::core::series;
using ramanbench::core::series::test::known_frame;
using ramanbench::core::series::test::known_metadata;

namespace {

constexpr std::size_t k_pixels = 256;
constexpr std::size_t k_block = 16;

[[noreturn]] void record_until_killed(const std::filesystem::path& path, int progress_fd) {
  auto format = series_format_from_path(path);
  auto w = open_series_writer(*format, path, known_metadata(k_pixels), {.block_frames = k_block});
  if (!w) _exit(10);
  SeriesRecorder rec(std::move(*w), k_pixels, {.ring_capacity = 1024, .flush_interval = std::chrono::milliseconds(50)});
  rec.start();
  std::uint64_t reported = 0;
  for (std::uint64_t s = 0;; ++s) {
    if (!rec.push(known_frame(s, k_pixels).view())) _exit(11);
    const auto written = rec.stats().frames_written;
    if (written != reported) {
      reported = written;
      const char beat = 'w';
      if (write(progress_fd, &beat, 1) != 1) _exit(12);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(100));  // the exposure of a fast device
  }
}

// Waits (generously) for `beats` progress reports from the child.
bool wait_for_progress(int fd, int beats) {
  for (int seen = 0; seen < beats;) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 60'000) <= 0) return false;
    char buf[64];
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n <= 0) return false;
    seen += static_cast<int>(n);
  }
  return true;
}

// Starts a recorder child on `path`, waits for `beats` block reports, waits `delay` more
// (not for anything: it moves the kill to a different point of the write cycle, a block being
// collected over ~2 ms, so some kills land inside a block write) and SIGKILLs it by pid.
// Returns whether the child made progress and was killed by the signal.
::testing::AssertionResult kill_recorder(const std::filesystem::path& path, int beats,
                                         std::chrono::microseconds delay) {
  int fds[2];
  if (pipe(fds) != 0) return ::testing::AssertionFailure() << "pipe failed";
  const pid_t pid = fork();
  if (pid < 0) return ::testing::AssertionFailure() << "fork failed";
  if (pid == 0) {
    close(fds[0]);
    record_until_killed(path, fds[1]);
  }
  close(fds[1]);
  const bool progressed = wait_for_progress(fds[0], beats);
  std::this_thread::sleep_for(delay);
  const bool sent = kill(pid, SIGKILL) == 0;
  int status = 0;
  const bool reaped = waitpid(pid, &status, 0) == pid;
  close(fds[0]);
  if (!progressed) return ::testing::AssertionFailure() << "the child made no progress";
  if (!sent || !reaped || !WIFSIGNALED(status) || WTERMSIG(status) != SIGKILL)
    return ::testing::AssertionFailure() << "the child was not killed by SIGKILL (status " << status << ")";
  return ::testing::AssertionSuccess();
}

// Every row of `c` is the known frame of its index, bit for bit (a contiguous prefix from 0).
::testing::AssertionResult holds_known_frames(const SeriesContents& c) {
  for (std::size_t i = 0; i < c.frames(); ++i) {
    const auto f = known_frame(i, k_pixels);
    if (c.seq[i] != i) return ::testing::AssertionFailure() << "row " << i << " has sequence " << c.seq[i];
    if (std::memcmp(&c.t_s[i], &f.t_s, sizeof(double)) != 0)
      return ::testing::AssertionFailure() << "row " << i << ": t_s";
    if (std::memcmp(&c.counts[i * k_pixels], f.counts.data(), k_pixels * sizeof(double)) != 0)
      return ::testing::AssertionFailure() << "row " << i << ": counts";
    if (!c.raw.empty() && std::memcmp(&c.raw[i * k_pixels], f.raw.data(), k_pixels * sizeof(std::uint16_t)) != 0)
      return ::testing::AssertionFailure() << "row " << i << ": raw";
  }
  return ::testing::AssertionSuccess();
}

// RAMANBENCH_SERIES_KILL_ROUNDS raises the number of kills for a longer soak.
int rounds() {
  const char* env = std::getenv("RAMANBENCH_SERIES_KILL_ROUNDS");
  return env ? std::max(1, std::atoi(env)) : 12;
}

class SeriesKill : public ::testing::TestWithParam<const char*> {};

TEST_P(SeriesKill, KilledRecorderLeavesAReadablePrefix) {
  ramanbench::test::TempDir dir;
  for (int round = 0; round < rounds(); ++round) {
    const auto path = dir / (std::to_string(round) + GetParam());
    ASSERT_TRUE(kill_recorder(path, 1 + round % 5, std::chrono::microseconds((round * 397) % 2500)))
        << "round " << round;

    auto c = read_series(path);
    ASSERT_TRUE(c) << "round " << round << ": " << c.error().what();
    ASSERT_GE(c->frames(), 1u) << "round " << round;
    ASSERT_TRUE(holds_known_frames(*c)) << "round " << round;
  }
}

// A killed series resumed: the file goes on after its last complete frame (a kill inside a
// block write leaves rows the resume cuts) and, finished, holds every frame exactly once.
TEST_P(SeriesKill, KilledThenResumedHoldsEveryFrameOnce) {
  ramanbench::test::TempDir dir;
  for (int round = 0; round < std::max(4, rounds() / 2); ++round) {
    const auto path = dir / ("resumed" + std::to_string(round) + GetParam());
    ASSERT_TRUE(kill_recorder(path, 1 + round % 3, std::chrono::microseconds((round * 613) % 2500)))
        << "round " << round;

    auto format = series_format_from_path(path);
    auto w = open_series_writer(*format, path, known_metadata(k_pixels), {.block_frames = k_block, .resume = true});
    ASSERT_TRUE(w) << "round " << round << ": " << w.error().what();
    ASSERT_TRUE((*w)->continuation()) << "round " << round;
    const std::uint64_t kept = (*w)->continuation()->frames;
    EXPECT_GE(kept, 1u) << "round " << round;
    EXPECT_EQ((*w)->next_sequence(), kept) << "round " << round;
    const std::uint64_t total = kept + 3 * k_block + 5;
    for (std::uint64_t s = (*w)->next_sequence(); s < total; ++s)
      ASSERT_TRUE((*w)->append(known_frame(s, k_pixels).view())) << "round " << round;
    ASSERT_TRUE((*w)->close()) << "round " << round;

    auto c = read_series(path);
    ASSERT_TRUE(c) << "round " << round << ": " << c.error().what();
    ASSERT_EQ(c->frames(), total) << "round " << round;
    ASSERT_TRUE(holds_known_frames(*c)) << "round " << round;
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, SeriesKill, ::testing::Values(".h5", ".csv"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           return std::string(std::string_view(p.param) == ".h5" ? "Hdf5" : "Csv");
                         });

}  // namespace
