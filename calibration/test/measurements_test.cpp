// The measurement CSV: round trip, sensor check, and bad rows named by line and column.
#include <gtest/gtest.h>

#include "ramanbench/calibration/measurements.hpp"

using namespace ramanbench::calibration;

namespace {
MeasurementSet sample() {
  MeasurementSet m;
  m.geometry = Geometry::mach_zehnder;
  m.T_s = 0.01;
  m.cycle_s = 0.5;
  for (int i = 0; i < 3; ++i)
    m.shots.push_back({{243000.0 + 0.5 * i, 1.25 + i, 0.01 * i, 9.8, -0.3, 1e-7 * i}, 0.4 + 0.01 * i});
  return m;
}
}  // namespace

TEST(Measurements, RoundTrip) {
  const auto m = sample();
  auto back = parse_measurements_csv(format_measurements_csv(m), "M.csv");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->geometry, Geometry::mach_zehnder);
  EXPECT_DOUBLE_EQ(back->T_s, 0.01);
  ASSERT_EQ(back->shots.size(), 3u);
  EXPECT_DOUBLE_EQ(back->shots[2].input.t_s, 243001.0);
  EXPECT_DOUBLE_EQ(back->shots[2].input.commanded_phase_rad, 3.25);
  EXPECT_DOUBLE_EQ(back->shots[1].probability, 0.41);
  EXPECT_DOUBLE_EQ(back->shots[2].input.kinematic_m, 2e-7);
  SensorConfig s;
  s.geometry = Geometry::mach_zehnder;
  s.T_s = 0.01;
  s.cycle_s = 0.5;
  EXPECT_TRUE(check_measurements_match(*back, s, "M.csv"));
  s.geometry = Geometry::butterfly;
  auto bad = check_measurements_match(*back, s, "M.csv");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("geometry mach-zehnder"), std::string::npos);
}

TEST(Measurements, BadRows) {
  std::string text = format_measurements_csv(sample());
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return parse_measurements_csv(t, "M.csv");
  };
  auto nan = replaced("0.41", "nan");
  ASSERT_FALSE(nan);
  EXPECT_NE(nan.error().message.find("M.csv:4: column 'probability'"), std::string::npos) << nan.error().message;
  auto out_of_range = replaced("0.41", "1.3");
  ASSERT_FALSE(out_of_range);
  EXPECT_NE(out_of_range.error().message.find("M.csv:4: probability 1.3"), std::string::npos);
  auto time = replaced("243001.000000", "243000.000000");
  ASSERT_FALSE(time);
  EXPECT_NE(time.error().message.find("M.csv:5: time not increasing"), std::string::npos) << time.error().message;
  auto column = replaced("kinematic_m", "kinematic");
  ASSERT_FALSE(column);
  EXPECT_NE(column.error().message.find("missing column 'kinematic_m'"), std::string::npos);
  auto no_sensor = parse_measurements_csv(text.substr(text.find('\n') + 1), "M.csv");
  ASSERT_FALSE(no_sensor);
  EXPECT_NE(no_sensor.error().message.find("geometry="), std::string::npos);
}
