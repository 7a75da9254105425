// `--config FILE` reader: every key type, comments, and errors naming the line.
#include <gtest/gtest.h>

#include "ramanbench/calibration/ins/ins_config.hpp"
#include "ramanbench/calibration/ins/ins_pipeline.hpp"

namespace ramanbench::calibration::ins {
namespace {

TEST(InsConfig, ParsesNumbersVectorsAndFlags) {
  auto c = parse_ins_config(
      "# drive 0708\nimu_time_offset_s = 0   # no latency\nantenna_lever_m = [0.1, -0.05, -0.7]\n"
      "use_float_fixes = false\narw_rad_per_sqrt_s = 2e-3\n",
      "c.toml");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_DOUBLE_EQ(c->imu_time_offset_s, 0.0);
  EXPECT_DOUBLE_EQ(c->antenna_lever_m.x(), 0.1);
  EXPECT_DOUBLE_EQ(c->antenna_lever_m.z(), -0.7);
  EXPECT_FALSE(c->use_float_fixes);
  EXPECT_DOUBLE_EQ(c->noise.arw_rad_per_sqrt_s, 2e-3);
  EXPECT_DOUBLE_EQ(c->mount_euler_deg.y(), -6.79);  // default kept
}

TEST(InsConfig, ErrorsNameTheLine) {
  auto unknown = parse_ins_config("\nfoo = 1\n", "c.toml");
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.error().message.find("c.toml:2: unknown key 'foo'"), std::string::npos);
  auto vec = parse_ins_config("imu_lever_m = [1, 2]\n", "c.toml");
  ASSERT_FALSE(vec);
  EXPECT_NE(vec.error().message.find("c.toml:1: imu_lever_m"), std::string::npos);
  EXPECT_FALSE(parse_ins_config("use_gnss_velocity = yes\n", "c.toml"));
  EXPECT_FALSE(parse_ins_config("vrw_m_s_per_sqrt_s = -1\n", "c.toml"));
  EXPECT_FALSE(parse_ins_config("static_speed_m_s\n", "c.toml"));
}

TEST(InsConfig, ScaleFactorOption) {
  EXPECT_FALSE(InsConfig{}.scale_factors);  // 15 states unless asked
  auto c = parse_ins_config("scale_factors = true\ngyro_scale_sigma = 1e-3\ninit_accel_scale_sigma = 2e-2\n", "c.toml");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_TRUE(c->scale_factors);
  EXPECT_DOUBLE_EQ(c->noise.gyro_scale_sigma, 1e-3);
  EXPECT_DOUBLE_EQ(c->init_accel_scale_sigma, 2e-2);
  auto bad = parse_ins_config("scale_tau_s = 0\n", "c.toml");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("c.toml"), std::string::npos);
}

TEST(InsOutage, ParsesStartDuration) {
  auto o = parse_outage("120.5:30");
  ASSERT_TRUE(o);
  EXPECT_DOUBLE_EQ(o->start_s, 120.5);
  EXPECT_DOUBLE_EQ(o->duration_s, 30.0);
  for (const char* bad : {"120", "a:10", "10:0", "10:-1", "-5:10", "10:", ":10", "10:5x"})
    EXPECT_FALSE(parse_outage(bad)) << bad;
}

}  // namespace
}  // namespace ramanbench::calibration::ins
