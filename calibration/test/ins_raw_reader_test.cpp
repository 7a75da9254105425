// The raw drive 0708 logs (gzip, time tags, g and deg/s): the raw path reproduces the
// converted excerpt imu_drive0708_0-300s.txt to its printed precision over all 30 000 rows,
// the full 549 s log converts, and corrupt or truncated gzip and bad tag headers are errors
// naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "ramanbench/calibration/ins/raw_log_reader.hpp"
#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/test_support.hpp"

namespace ramanbench::calibration::ins {
namespace {

std::filesystem::path drive_dir(const std::filesystem::path& shared) {
  return shared / "data/ins/rtklibexplorer_drive0708";
}

TEST(InsRawReader, ReproducesTheConvertedExcerpt) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const auto dir = drive_dir(shared);
  auto raw = read_raw_imu(dir / "raw/imu_1934.csv.gz");
  ASSERT_TRUE(raw) << raw.error().message;
  auto excerpt = read_imu_text(dir / "imu_drive0708_0-300s.txt");
  ASSERT_TRUE(excerpt) << excerpt.error().message;
  ASSERT_EQ(excerpt->size(), 30000u);
  ASSERT_GT(raw->records.size(), excerpt->size());
  EXPECT_EQ(raw->gps_week, 2374);
  // The README: the stretch is about 1 + 257 ppm.
  EXPECT_NEAR((raw->stretch - 1.0) * 1e6, 257.0, 1.0);
  // Printed as %.4f (s), %.7f (rad/s) and %.5f (m/s^2): agree to half a last digit, plus
  // rounding slack (for time, the converter's own 2.4e-7 s resolution at 1.75e9 s since 1970).
  double worst_t = 0, worst_w = 0, worst_f = 0;
  for (std::size_t i = 0; i < excerpt->size(); ++i) {
    const ImuRecord& e = (*excerpt)[i];
    const ImuRecord& r = raw->records[i];
    worst_t = std::max(worst_t, std::abs(e.t_s - r.t_s));
    worst_w = std::max(worst_w, (e.gyro_rad_s - r.gyro_rad_s).cwiseAbs().maxCoeff());
    worst_f = std::max(worst_f, (e.accel_m_s2 - r.accel_m_s2).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst_t, 0.5e-4 + 1e-6);
  EXPECT_LE(worst_w, 0.5e-7 + 1e-12);
  EXPECT_LE(worst_f, 0.5e-5 + 1e-10);
  // The first raw sample after the excerpt is 300 s after the first one.
  EXPECT_GE(raw->records[excerpt->size()].t_s - raw->records.front().t_s, 300.0 - 1e-6);
}

TEST(InsRawReader, FullLogSpansTheTagDuration) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const auto dir = drive_dir(shared);
  auto raw = read_raw_imu(dir / "raw/imu_1934.csv.gz");
  ASSERT_TRUE(raw) << raw.error().message;
  EXPECT_EQ(raw->records.size(), 54860u);
  auto tag_bytes = read_gzip_file(dir / "raw/imu_1934.csv.tag.gz");
  ASSERT_TRUE(tag_bytes);
  auto tag = parse_time_tag(*tag_bytes, "tag");
  ASSERT_TRUE(tag) << tag.error().message;
  EXPECT_EQ(tag->pairs.size(), 37632u);
  // 19:34:21.854 GPST, GPS week 2374.
  EXPECT_NEAR(std::fmod(tag->start_gpst_s, 86400.0), 19 * 3600 + 34 * 60 + 21.854, 1e-3);
  const double span = raw->records.back().t_s - raw->records.front().t_s;
  EXPECT_NEAR(span, tag->duration_s(), 1e-6);
  EXPECT_NEAR(span, 548.6, 0.2);  // the README's duration, rounded
  auto gnss = read_rtklib_pos_gz(dir / "raw/gnss_1934_sf.pos.gz");
  ASSERT_TRUE(gnss) << gnss.error().message;
  EXPECT_EQ(gnss->size(), 2197u);
}

class InsRawBadInput : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& name, const std::string& bytes) {
    const auto p = dir_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
  test::TempDir dir_;
};

TEST_F(InsRawBadInput, TruncatedAndCorruptGzipNameTheFile) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  auto whole = read_file(drive_dir(shared) / "raw/gnss_1934_sf.pos.gz");
  ASSERT_TRUE(whole);
  const auto cut = write("cut.pos.gz", whole->substr(0, whole->size() / 2));
  auto r = read_rtklib_pos_gz(cut);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("cut.pos.gz: truncated"), std::string::npos) << r.error().message;

  std::string bad = *whole;
  for (std::size_t i = 40; i < 240; ++i) bad[i] = static_cast<char>(bad[i] ^ 0x5a);
  const auto corrupt = write("corrupt.pos.gz", bad);
  r = read_rtklib_pos_gz(corrupt);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("corrupt.pos.gz: "), std::string::npos) << r.error().message;

  const auto plain = write("plain.pos.gz", "% not gzip at all\n");
  r = read_rtklib_pos_gz(plain);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("plain.pos.gz: not a gzip file"), std::string::npos) << r.error().message;
}

TEST_F(InsRawBadInput, BadTagHeaderNamesTheFile) {
  std::string tag(76 + 16, '\0');
  std::memcpy(tag.data(), "NOTATAG", 7);
  auto t = parse_time_tag(tag, "x.tag");
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("x.tag: not an RTKLIB time-tag file"), std::string::npos);
  std::memcpy(tag.data(), "TIMETAG", 7);
  t = parse_time_tag(tag, "x.tag");  // time 0: before the GPS epoch
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("x.tag: bad GPST start"), std::string::npos) << t.error().message;
  const std::uint32_t start = 1751994000;  // 2025-07-08
  std::memcpy(tag.data() + 64, &start, 4);
  t = parse_time_tag(tag.substr(0, tag.size() - 3), "x.tag");
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("not whole (tick, position) pairs"), std::string::npos) << t.error().message;
}

TEST_F(InsRawBadInput, MissingTagAndBadCsvLine) {
  const auto csv = write("imu.csv.gz", "");
  auto r = read_raw_imu(csv);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("imu.csv.tag.gz not found"), std::string::npos) << r.error().message;
  TimeTag tag;
  tag.start_gpst_s = 1751994000;
  tag.pairs = {{0, 0}, {20, 100}};
  auto c = convert_raw_imu("0.1,0,1,0,0,0,100\n0.1,0,1,x,0,0,110\n", tag, "imu.csv");
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("imu.csv:2: field 4"), std::string::npos) << c.error().message;
  c = convert_raw_imu("0.1,0,1,0,0,0,100\n0.1,0,1,0,0,0,120\n", tag, "imu.csv");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_NEAR(c->records[1].accel_m_s2.z(), k_drive0708_g0_m_s2, 1e-12);
  EXPECT_NEAR(c->records[1].t_s - c->records[0].t_s, 0.020, 1e-9);
}

}  // namespace
}  // namespace ramanbench::calibration::ins
