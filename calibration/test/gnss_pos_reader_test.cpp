// RTKLIB .pos and IMU text readers: time conversion, units, signs, and every malformed input
// reported with its file and line.
#include <gtest/gtest.h>

#include <cmath>

#include "ramanbench/calibration/ins/earth_model.hpp"
#include "ramanbench/calibration/ins/gnss_pos_reader.hpp"
#include "ramanbench/calibration/ins/imu_text_reader.hpp"

namespace ramanbench::calibration::ins {
namespace {

constexpr const char* k_header =
    "%  GPST            latitude(deg) longitude(deg) height(m) Q ns sdn sde sdu sdne sdeu sdun age ratio vn ve vu\n";
constexpr const char* k_line =
    "2025/07/08 19:34:21.999 40.0966268 -105.1474483 1601.4750000 1.0000000 21.0000000 0.0098995 0.0098995 "
    "0.0100000 0.0000000 0.0000000 0.0000000 0.0000000 0.0000000 0.0020000 0.0010000 -0.0210000 0.0537401 "
    "0.0537401 0.0537401 0.0000000 0.0000000 0.0000000\n";

TEST(GnssPosReader, ParsesCalendarTimeUnitsAndUpVelocity) {
  auto r = parse_rtklib_pos(std::string(k_header) + k_line, "x.pos");
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->size(), 1u);
  const GnssEpoch& e = r->front();
  EXPECT_NEAR(e.t_s, 243261.999, 1e-6);  // Tuesday of GPS week 2374, as the IMU file's tags
  EXPECT_NEAR(e.lat_rad, 40.0966268 * k_deg, 1e-12);
  EXPECT_NEAR(e.lon_rad, -105.1474483 * k_deg, 1e-12);
  EXPECT_EQ(e.quality, 1);
  EXPECT_TRUE(e.has_velocity);
  EXPECT_NEAR(e.v_ned_m_s.z(), 0.021, 1e-12);  // vu = -0.021 up is +0.021 down
  EXPECT_NEAR(e.sigma_ned_m.z(), 0.01, 1e-12);
}

TEST(GnssPosReader, WeekSowFormAndNoVelocity) {
  auto r = parse_rtklib_pos("2374 243261.999 40.0 -105.0 1600 2 10 0.1 0.1 0.2\n", "y.pos");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_NEAR(r->front().t_s, 243261.999, 1e-9);
  EXPECT_EQ(r->front().quality, 2);
  EXPECT_FALSE(r->front().has_velocity);
}

TEST(GnssPosReader, ReportsFileAndLine) {
  auto r = parse_rtklib_pos(std::string(k_header) + k_line + "2025/07/08 19:34:22.249 40.0 abc\n", "bad.pos");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::parse_error);
  EXPECT_NE(r.error().message.find("bad.pos:3:"), std::string::npos) << r.error().message;
  auto d = parse_rtklib_pos("2025/13/08 19:34:22.249 40 -105 1600 1 10 0.1 0.1 0.2\n", "date.pos");
  ASSERT_FALSE(d);
  EXPECT_NE(d.error().message.find("date.pos:1: bad GPST"), std::string::npos) << d.error().message;
  EXPECT_FALSE(parse_rtklib_pos(std::string(k_header), "empty.pos"));
  auto m = read_rtklib_pos("/nonexistent/gnss.pos");
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().code, Errc::not_found);
  EXPECT_NE(m.error().message.find("/nonexistent/gnss.pos"), std::string::npos);
}

TEST(GnssPosReader, SortsOutOfOrderAndDropsDuplicates) {
  std::vector<GnssEpoch> e(5);
  const double t[] = {10.0, 10.5, 10.25, 10.5, 11.0};
  for (int i = 0; i < 5; ++i) {
    e[static_cast<std::size_t>(i)].t_s = t[i];
    e[static_cast<std::size_t>(i)].line = i + 1;
  }
  const GnssOrderReport rep = sort_gnss_epochs(e);
  EXPECT_EQ(rep.out_of_order, 1);
  EXPECT_EQ(rep.duplicates, 1);
  ASSERT_EQ(e.size(), 4u);
  EXPECT_DOUBLE_EQ(e[1].t_s, 10.25);
  EXPECT_EQ(e[2].line, 2);  // the first of the two 10.5 s epochs is kept
}

TEST(ImuTextReader, ParsesRowsAndRejectsBadOnes) {
  auto r = parse_imu_text("# header\n243261.8540 -0.01 0.05 0.003 1.16 0.26 9.93\n\n243261.864 0 0 0 1 2 3\n", "i.txt");
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->size(), 2u);
  EXPECT_DOUBLE_EQ((*r)[0].gyro_rad_s.y(), 0.05);
  EXPECT_DOUBLE_EQ((*r)[1].accel_m_s2.z(), 3.0);
  EXPECT_EQ((*r)[1].line, 4);
  auto short_row = parse_imu_text("1 2 3\n", "s.txt");
  ASSERT_FALSE(short_row);
  EXPECT_NE(short_row.error().message.find("s.txt:1: expected 7 numbers"), std::string::npos);
  auto nan_row = parse_imu_text("1 2 3 4 5 6 7\n2 nan 3 4 5 6 7\n", "n.txt");
  ASSERT_FALSE(nan_row);
  EXPECT_NE(nan_row.error().message.find("n.txt:2:"), std::string::npos) << nan_row.error().message;
  EXPECT_FALSE(parse_imu_text("1 2 3 4 5 6 7 8\n", "long.txt"));
  auto missing = read_imu_text("/nonexistent/imu.txt");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, Errc::not_found);
}

}  // namespace
}  // namespace ramanbench::calibration::ins
