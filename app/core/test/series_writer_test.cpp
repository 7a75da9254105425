// The HDF5 and CSV series writers: round trip of known frames bit for bit with timestamps
// and metadata, CSV resume after a cut row, refusals before any frame, and a full disk
// (RLIMIT_FSIZE in a child process) that keeps every frame written before it.
#include <gtest/gtest.h>

#include <sched.h>
#include <signal.h>
#include <sys/mount.h>

#include <cstring>
#include <fstream>

#include "ramanbench/core/series/series_writer.hpp"
#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/test_support.hpp"
#include "series_support.hpp"

using namespace ramanbench;
using namespace ramanbench::core::series;
using ramanbench::core::series::test::known_frame;
using ramanbench::core::series::test::known_metadata;

namespace {

constexpr std::size_t k_pixels = 64;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Frames [0, n) of `c` are the known frames first_seq.. exactly.
void expect_known_frames(const SeriesContents& c, std::size_t n, bool with_raw, std::uint64_t first_seq = 0) {
  ASSERT_EQ(c.frames(), n);
  ASSERT_EQ(c.counts.size(), n * k_pixels);
  for (std::size_t i = 0; i < n; ++i) {
    const auto f = known_frame(first_seq + i, k_pixels);
    ASSERT_EQ(c.seq[i], f.seq) << "row " << i;
    ASSERT_TRUE(same_bits(c.t_s[i], f.t_s)) << "row " << i;
    for (std::size_t p = 0; p < k_pixels; ++p) {
      ASSERT_TRUE(same_bits(c.counts[i * k_pixels + p], f.counts[p])) << "row " << i << " pixel " << p;
      if (with_raw) {
        ASSERT_EQ(c.raw[i * k_pixels + p], f.raw[p]) << "row " << i << " pixel " << p;
      }
    }
  }
}

void expect_metadata(const SeriesMetadata& got, const SeriesMetadata& want) {
  EXPECT_EQ(got.instrument, want.instrument);
  EXPECT_EQ(got.serial, want.serial);
  EXPECT_EQ(got.integration_ms, want.integration_ms);
  EXPECT_EQ(got.excitation_nm, want.excitation_nm);
  EXPECT_EQ(got.power_mw, want.power_mw);
  EXPECT_EQ(got.start_time_utc, want.start_time_utc);
  EXPECT_EQ(got.software_version, want.software_version);
  EXPECT_EQ(got.x_unit, want.x_unit);
  ASSERT_EQ(got.x.size(), want.x.size());
  for (std::size_t p = 0; p < want.x.size(); ++p) EXPECT_TRUE(same_bits(got.x[p], want.x[p])) << p;
}

class SeriesWriterFormats : public ::testing::TestWithParam<SeriesFormat> {
 protected:
  [[nodiscard]] std::filesystem::path file(const ramanbench::test::TempDir& dir) const {
    return dir / (GetParam() == SeriesFormat::hdf5 ? "series.h5" : "series.csv");
  }
  [[nodiscard]] bool with_raw() const { return GetParam() == SeriesFormat::hdf5; }
};

TEST_P(SeriesWriterFormats, RoundTripsKnownFramesBitForBit) {
  ramanbench::test::TempDir dir;
  const auto path = file(dir);
  const auto meta = known_metadata(k_pixels);
  auto w = open_series_writer(GetParam(), path, meta, {.block_frames = 8});
  ASSERT_TRUE(w) << w.error().what();
  // 21 frames: two whole blocks and a partial one that only close() writes.
  for (std::uint64_t s = 0; s < 21; ++s) ASSERT_TRUE((*w)->append(known_frame(s, k_pixels).view()));
  EXPECT_EQ((*w)->frames_written(), 16u);
  EXPECT_EQ((*w)->pending_frames(), 5u);
  ASSERT_TRUE((*w)->close());
  EXPECT_EQ((*w)->frames_written(), 21u);
  EXPECT_EQ((*w)->bytes_written(), std::filesystem::file_size(path));

  auto c = read_series(path);
  ASSERT_TRUE(c) << c.error().what();
  expect_known_frames(*c, 21, with_raw());
  expect_metadata(c->meta, meta);
  EXPECT_FALSE(c->cut_last_line);
}

TEST_P(SeriesWriterFormats, FlushMakesCollectedFramesReadableWhileOpen) {
  ramanbench::test::TempDir dir;
  const auto path = file(dir);
  auto w = open_series_writer(GetParam(), path, known_metadata(k_pixels), {.block_frames = 100});
  ASSERT_TRUE(w);
  for (std::uint64_t s = 0; s < 3; ++s) ASSERT_TRUE((*w)->append(known_frame(s, k_pixels).view()));
  ASSERT_TRUE((*w)->flush());
  if (GetParam() == SeriesFormat::csv) {  // HDF5 1.10 locks a file open for writing
    auto c = read_series(path);
    ASSERT_TRUE(c) << c.error().what();
    expect_known_frames(*c, 3, false);
  }
  ASSERT_TRUE((*w)->close());
  auto c = read_series(path);
  ASSERT_TRUE(c) << c.error().what();
  expect_known_frames(*c, 3, with_raw());
}

TEST_P(SeriesWriterFormats, RefusesAnExistingFileAndAMissingFolder) {
  ramanbench::test::TempDir dir;
  const auto path = file(dir);
  { std::ofstream(path) << "precious\n"; }
  auto w = open_series_writer(GetParam(), path, known_metadata(k_pixels));
  ASSERT_FALSE(w);
  EXPECT_NE(w.error().message.find(path.string()), std::string::npos) << w.error().message;
  auto text = read_file(path);
  ASSERT_TRUE(text);
  EXPECT_EQ(*text, "precious\n");  // never overwritten

  const auto missing = dir / "no-such-folder" / path.filename().string();
  auto m = open_series_writer(GetParam(), missing, known_metadata(k_pixels));
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().code, Errc::io_error);
  EXPECT_NE(m.error().message.find(missing.string()), std::string::npos) << m.error().message;
}

TEST_P(SeriesWriterFormats, RejectsAFrameOfTheWrongSize) {
  ramanbench::test::TempDir dir;
  auto w = open_series_writer(GetParam(), file(dir), known_metadata(k_pixels));
  ASSERT_TRUE(w);
  auto r = (*w)->append(known_frame(0, k_pixels - 1).view());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_argument);
  EXPECT_NE(r.error().message.find("63"), std::string::npos) << r.error().message;
}

TEST_P(SeriesWriterFormats, FolderNotWritableFailsAtOpen) {
  // Root ignores permission bits, so the child drops to nobody first when it runs as root.
  ramanbench::test::TempDir dir;
  const auto locked = dir / "locked";
  std::filesystem::create_directory(locked);
  std::filesystem::permissions(locked, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec |
                                           std::filesystem::perms::group_read | std::filesystem::perms::others_read |
                                           std::filesystem::perms::group_exec | std::filesystem::perms::others_exec);
  const auto path = locked / file(dir).filename().string();
  const auto format = GetParam();
  auto [rc, message] = ramanbench::core::series::test::run_in_child_capture([&](int fd) {
    if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) return 10;
    auto w = open_series_writer(format, path, known_metadata(k_pixels));
    if (w) return 11;
    ramanbench::core::series::test::write_to(fd, w.error().what());
    return 0;
  });
  ASSERT_EQ(rc, 0) << message;
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("Permission denied"), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST_P(SeriesWriterFormats, FullDiskStopsWithAnErrorNamingTheFileAndKeepsEarlierFrames) {
  // RLIMIT_FSIZE makes the kernel refuse writes past a size (EFBIG) exactly as a full disk
  // refuses them (ENOSPC), deterministically, for root too; SIGXFSZ is ignored so the write
  // returns the error instead of killing the process.
  ramanbench::test::TempDir dir;
  const auto path = file(dir);
  const auto format = GetParam();
  auto [rc, message] = ramanbench::core::series::test::run_in_child_capture([&](int fd) {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{512 * 1024, 512 * 1024};
    if (setrlimit(RLIMIT_FSIZE, &limit) != 0) return 10;
    auto w = open_series_writer(format, path, known_metadata(k_pixels), {.block_frames = 4});
    if (!w) {
      ramanbench::core::series::test::write_to(fd, w.error().what());
      return 11;
    }
    for (std::uint64_t s = 0; s < 10000; ++s) {
      if (auto r = (*w)->append(known_frame(s, k_pixels).view()); !r) {
        ramanbench::core::series::test::write_to(fd, r.error().what());
        // Later calls repeat the error instead of writing on.
        if ((*w)->append(known_frame(s + 1, k_pixels).view())) return 13;
        (void)(*w)->close();
        return 0;
      }
    }
    return 12;
  });
  ASSERT_EQ(rc, 0) << message;
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("File too large"), std::string::npos) << message;
  EXPECT_NE(message.find("frames kept"), std::string::npos) << message;

  auto c = read_series(path);
  ASSERT_TRUE(c) << c.error().what();
  ASSERT_GE(c->frames(), 4u);
  expect_known_frames(*c, c->frames(), with_raw());
  EXPECT_FALSE(c->cut_last_line);
  EXPECT_NE(message.find(std::to_string(c->frames()) + " frames kept"), std::string::npos) << message;
}

TEST_P(SeriesWriterFormats, FullTmpfsStopsWithNoSpaceLeftAndKeepsEarlierFrames) {
  // A real ENOSPC: a 512 KiB tmpfs mounted in a private mount namespace of a child process
  // (needs CAP_SYS_ADMIN; skipped without it), so nothing stays mounted after the test.
  ramanbench::test::TempDir dir;
  const auto mount_point = dir / "small";
  std::filesystem::create_directory(mount_point);
  const auto path = mount_point / file(dir).filename().string();
  const auto format = GetParam();
  const bool with_raw_counts = with_raw();
  auto [rc, message] = ramanbench::core::series::test::run_in_child_capture([&](int fd) {
    if (unshare(CLONE_NEWNS) != 0 || mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0 ||
        mount("tmpfs", mount_point.c_str(), "tmpfs", 0, "size=512k") != 0)
      return 77;
    auto w = open_series_writer(format, path, known_metadata(k_pixels), {.block_frames = 4});
    if (!w) return 11;
    std::string error;
    for (std::uint64_t s = 0; s < 100000 && error.empty(); ++s)
      if (auto r = (*w)->append(known_frame(s, k_pixels).view()); !r) error = r.error().what();
    (void)(*w)->close();
    if (error.empty()) return 12;
    auto c = read_series(path);
    if (!c) {
      ramanbench::core::series::test::write_to(fd, error + "\n" + c.error().what());
      return 13;
    }
    for (std::size_t i = 0; i < c->frames(); ++i) {
      const auto f = known_frame(i, k_pixels);
      if (c->seq[i] != i || std::memcmp(&c->counts[i * k_pixels], f.counts.data(), k_pixels * sizeof(double)) != 0 ||
          (with_raw_counts && std::memcmp(&c->raw[i * k_pixels], f.raw.data(), k_pixels * 2) != 0))
        return 14;
    }
    ramanbench::core::series::test::write_to(fd, error + "\n" + std::to_string(c->frames()));
    return 0;
  });
  if (rc == 77) RAMANBENCH_MISSING("a tmpfs mount (needs root, CAP_SYS_ADMIN)");
  ASSERT_EQ(rc, 0) << message;
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("No space left on device"), std::string::npos) << message;
  const auto kept = message.substr(message.rfind('\n') + 1);
  EXPECT_GE(std::stoul(kept), 4u) << message;
  EXPECT_NE(message.find(kept + " frames kept"), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(Formats, SeriesWriterFormats, ::testing::Values(SeriesFormat::hdf5, SeriesFormat::csv),
                         [](const ::testing::TestParamInfo<SeriesFormat>& p) {
                           return std::string(p.param == SeriesFormat::hdf5 ? "Hdf5" : "Csv");
                         });

// --resume of either format: the file goes on after its last frame, keeps its own start time
// (timestamps count from it), and a file of another series is refused, untouched, with the
// difference named.
TEST_P(SeriesWriterFormats, ResumeContinuesAfterTheLastFrameAndKeepsTheFilesStart) {
  ramanbench::test::TempDir dir;
  const auto path = file(dir);
  const auto meta = known_metadata(k_pixels);
  {
    auto w = open_series_writer(GetParam(), path, meta, {.block_frames = 3});
    ASSERT_TRUE(w);
    for (std::uint64_t s = 0; s < 5; ++s) ASSERT_TRUE((*w)->append(known_frame(s, k_pixels).view()));
    ASSERT_TRUE((*w)->close());
    EXPECT_FALSE((*w)->continuation());
  }
  auto later = meta;
  later.start_time_utc = "2026-12-15T08:00:00.000Z";
  auto w = open_series_writer(GetParam(), path, later, {.block_frames = 3, .resume = true});
  ASSERT_TRUE(w) << w.error().what();
  ASSERT_TRUE((*w)->continuation());
  EXPECT_EQ((*w)->continuation()->frames, 5u);
  EXPECT_EQ((*w)->continuation()->rows_cut, 0u);
  EXPECT_EQ((*w)->continuation()->start_time_utc, meta.start_time_utc);
  EXPECT_TRUE(same_bits((*w)->continuation()->last_t_s, known_frame(4, k_pixels).t_s));
  EXPECT_EQ((*w)->next_sequence(), 5u);
  for (std::uint64_t s = 5; s < 12; ++s) ASSERT_TRUE((*w)->append(known_frame(s, k_pixels).view()));
  ASSERT_TRUE((*w)->close());
  EXPECT_EQ((*w)->frames_written(), 7u);
  auto c = read_series(path);
  ASSERT_TRUE(c) << c.error().what();
  expect_known_frames(*c, 12, with_raw());
  expect_metadata(c->meta, meta);
}

TEST_P(SeriesWriterFormats, ResumeRefusesAnotherSeriesAndLeavesTheFileAlone) {
  ramanbench::test::TempDir dir;
  const auto path = file(dir);
  const auto meta = known_metadata(k_pixels);
  {
    auto w = open_series_writer(GetParam(), path, meta, {.block_frames = 2});
    ASSERT_TRUE(w);
    for (std::uint64_t s = 0; s < 4; ++s) ASSERT_TRUE((*w)->append(known_frame(s, k_pixels).view()));
    ASSERT_TRUE((*w)->close());
  }
  const auto before = read_file(path);
  ASSERT_TRUE(before);
  std::vector<std::pair<SeriesMetadata, std::string>> others;
  others.emplace_back(known_metadata(k_pixels + 1), "the file has 64 pixels, the device 65");
  auto shifted = meta;
  shifted.x[7] = std::nextafter(shifted.x[7], 1e9);
  others.emplace_back(
      shifted,
      "the x axis differs from the device's at pixel 7 (342.09864197523086 in the file, 342.0986419752309 now)");
  auto slower = meta;
  slower.integration_ms = 2.5;
  others.emplace_back(slower, "the file's integration is 1.25 ms, this run's 2.5 ms");
  auto other_unit = meta;
  other_unit.serial = "SIM-0099";
  others.emplace_back(other_unit, "the file was recorded by serial SIM-0042, the device now is serial SIM-0099");
  auto shift_axis = meta;
  shift_axis.x_unit = "cm-1";
  others.emplace_back(shift_axis, "x is in nm in the file, in cm-1 now");
  if (GetParam() == SeriesFormat::hdf5) {
    auto no_raw = meta;
    no_raw.store_raw = false;
    others.emplace_back(no_raw, "the file keeps raw counts and this run does not");
  }
  for (const auto& [other, why] : others) {
    auto w = open_series_writer(GetParam(), path, other, {.resume = true});
    ASSERT_FALSE(w) << why;
    EXPECT_EQ(w.error().message, path.string() + ": cannot continue the series: " + why +
                                     " (move the file away to take the series again)");
    auto after = read_file(path);
    ASSERT_TRUE(after);
    EXPECT_TRUE(*after == *before) << why << ": the file changed";
  }
  // Not a series at all: refused, never replaced.
  const auto junk = dir / path.filename().string().insert(0, "junk-");
  { std::ofstream(junk) << "precious\n"; }
  auto j = open_series_writer(GetParam(), junk, meta, {.resume = true});
  ASSERT_FALSE(j);
  EXPECT_EQ(j.error().message.rfind(junk.string(), 0), 0u) << j.error().message;
  auto text = read_file(junk);
  ASSERT_TRUE(text);
  EXPECT_EQ(*text, "precious\n");
  // Nothing to continue: a new file.
  const auto fresh = dir / path.filename().string().insert(0, "fresh-");
  auto f = open_series_writer(GetParam(), fresh, meta, {.resume = true});
  ASSERT_TRUE(f) << f.error().what();
  EXPECT_FALSE((*f)->continuation());
  EXPECT_EQ((*f)->next_sequence(), 0u);
}

TEST(CsvSeriesWriter, ResumeDropsTheCutRowAndContinuesTheSequence) {
  ramanbench::test::TempDir dir;
  const auto path = dir / "series.csv";
  const auto meta = known_metadata(k_pixels);
  {
    auto w = open_csv_series_writer(path, meta, {.block_frames = 1});
    ASSERT_TRUE(w);
    for (std::uint64_t s = 0; s < 5; ++s) ASSERT_TRUE((*w)->append(known_frame(s, k_pixels).view()));
    ASSERT_TRUE((*w)->close());
  }
  // A crash in the middle of a row: half of row 5 is on disk, without its newline.
  { std::ofstream(path, std::ios::app) << "5,0.33,1000.5,-0"; }
  auto cut = read_csv_series(path);
  ASSERT_TRUE(cut) << cut.error().what();
  EXPECT_TRUE(cut->cut_last_line);
  expect_known_frames(*cut, 5, false);

  auto w = open_csv_series_writer(path, meta, {.block_frames = 2, .resume = true});
  ASSERT_TRUE(w) << w.error().what();
  EXPECT_EQ((*w)->next_sequence(), 5u);
  for (std::uint64_t s = 5; s < 9; ++s) ASSERT_TRUE((*w)->append(known_frame(s, k_pixels).view()));
  ASSERT_TRUE((*w)->close());
  auto c = read_csv_series(path);
  ASSERT_TRUE(c) << c.error().what();
  EXPECT_FALSE(c->cut_last_line);
  expect_known_frames(*c, 9, false);
}

TEST(CsvSeriesWriter, ResumeRefusesAnotherAxis) {
  ramanbench::test::TempDir dir;
  const auto path = dir / "series.csv";
  {
    auto w = open_csv_series_writer(path, known_metadata(k_pixels));
    ASSERT_TRUE(w);
    ASSERT_TRUE((*w)->close());
  }
  auto w = open_csv_series_writer(path, known_metadata(k_pixels + 1), {.resume = true});
  ASSERT_FALSE(w);
  EXPECT_NE(w.error().message.find(path.string()), std::string::npos) << w.error().message;
}

TEST(CsvSeriesWriter, HeaderIsPlainKeyValueLinesAndAColumnRow) {
  ramanbench::test::TempDir dir;
  const auto path = dir / "series.csv";
  auto w = open_csv_series_writer(path, known_metadata(3));
  ASSERT_TRUE(w);
  ASSERT_TRUE((*w)->close());
  auto text = read_file(path);
  ASSERT_TRUE(text);
  EXPECT_EQ(
      *text,
      "# RamanBench series\n# format: ramanbench-series-1\n# instrument: simulated Ocean Optics USB2000+\n"
      "# serial: SIM-0042\n# integration_ms: 1.25\n# excitation_nm: 785\n# power_mw: 99.5\n"
      "# start_time_utc: 2026-12-14T22:31:05.123Z\n# software_version: RamanBench test\n# pixels: 3\n"
      "# x_unit: nm\nseq,t_s,339.5,339.8712345678901,340.24246913578025\n");  // Python repr() gives the same digits
}

TEST(CsvSeriesReader, NamesTheLineOfABadRow) {
  ramanbench::test::TempDir dir;
  const auto path = dir / "series.csv";
  {
    auto w = open_csv_series_writer(path, known_metadata(3));
    ASSERT_TRUE(w);
    ASSERT_TRUE((*w)->close());
  }
  { std::ofstream(path, std::ios::app) << "0,0.5,1,2\n"; }
  auto c = read_csv_series(path);
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("series.csv:13: 4 cells, expected 5"), std::string::npos) << c.error().message;
}

}  // namespace
