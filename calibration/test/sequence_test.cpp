// Pulse weights and moment sums against the table of docs/calibration.md, "Pulse sequences and moment sums".
#include <gtest/gtest.h>

#include "ramanbench/calibration/sequence.hpp"

using namespace ramanbench::calibration;

TEST(Sequence, MachZehnderMomentSums) {
  const auto s = make_sequence(Geometry::mach_zehnder);
  const double T = 0.05;
  EXPECT_EQ(s.count, 3u);
  EXPECT_DOUBLE_EQ(s.moment(0, T), 0.0);
  EXPECT_NEAR(s.moment(1, T), 0.0, 1e-15);
  EXPECT_NEAR(s.moment(2, T), 2 * T * T, 1e-15);
  EXPECT_NEAR(s.moment(3, T), 6 * T * T * T, 1e-15);
  EXPECT_NEAR(s.moment(4, T), 14 * T * T * T * T, 1e-15);
  EXPECT_DOUBLE_EQ(s.total_area_pi2(), 4.0);
  EXPECT_DOUBLE_EQ(s.duration_s(T), 2 * T);
}

TEST(Sequence, ButterflyCancelsConstantAcceleration) {
  const auto s = make_sequence(Geometry::butterfly);
  const double T = 0.1;
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.moment(0, T), 0.0);
  EXPECT_NEAR(s.moment(1, T), 0.0, 1e-15);
  EXPECT_NEAR(s.moment(2, T), 0.0, 1e-15);
  EXPECT_NEAR(s.moment(3, T), -1.5 * T * T * T, 1e-15);
  EXPECT_NEAR(s.moment(4, T), -6 * T * T * T * T, 1e-15);
  EXPECT_DOUBLE_EQ(s.total_area_pi2(), 6.0);
}

TEST(Sequence, GeometryNames) {
  EXPECT_EQ(parse_geometry("butterfly"), Geometry::butterfly);
  EXPECT_EQ(parse_geometry("mach-zehnder"), Geometry::mach_zehnder);
  EXPECT_FALSE(parse_geometry("mach_zehnder"));
  EXPECT_EQ(to_string(Geometry::mach_zehnder), "mach-zehnder");
}
