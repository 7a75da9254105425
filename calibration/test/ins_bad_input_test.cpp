// Bad input through the whole run on the first 50 s of drive 0708: IMU time tags that
// repeat or jump, GNSS epochs out of order, float fixes, no static start, no motion. Each
// case is handled (and counted) or fails with a message that says what and where.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fmt/core.h>
#include <limits>

#include "ramanbench/calibration/ins/ins_pipeline.hpp"
#include "ramanbench/test_support.hpp"

namespace ramanbench::calibration::ins {
namespace {

struct Cut {
  std::vector<ImuRecord> imu;
  std::vector<GnssEpoch> gnss;
};

Cut first_seconds(const std::filesystem::path& shared, double seconds) {
  const auto dir = shared / "data/ins/rtklibexplorer_drive0708";
  auto imu = read_imu_text(dir / "imu_drive0708_0-300s.txt");
  auto gnss = read_rtklib_pos(dir / "gnss_drive0708_0-300s.pos");
  Cut c;
  if (!imu || !gnss) {
    ADD_FAILURE() << "cannot read drive 0708";
    return c;
  }
  const double t_end = imu->front().t_s + seconds;
  for (const auto& r : *imu)
    if (r.t_s < t_end) c.imu.push_back(r);
  for (const auto& g : *gnss)
    if (g.t_s < t_end) c.gnss.push_back(g);
  return c;
}

bool all_finite(const InsRun& run) {
  return std::all_of(run.rows.begin(), run.rows.end(), [](const TrajectoryRow& r) {
    return r.euler_rad.allFinite() && r.v_ned_m_s.allFinite() && std::isfinite(r.lat_rad) && std::isfinite(r.h_m) &&
           r.gyro_bias_sigma_rad_s.allFinite();
  });
}

TEST(InsBadInput, CleanCutIsTheBaseline) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const Cut c = first_seconds(shared, 50);
  auto run = run_ins(c.imu, c.gnss, InsConfig{}, {});
  ASSERT_TRUE(run) << run.error().message;
  EXPECT_EQ(run->stats.imu_repeats_skipped, 0);
  EXPECT_EQ(run->stats.gnss_out_of_order, 0);
  EXPECT_EQ(run->stats.gnss_float_used, 8);  // the 8 Q = 2 epochs of the drive are all in here
  EXPECT_TRUE(all_finite(*run));
}

TEST(InsBadInput, RepeatedImuTimeTagsAreSkipped) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  Cut c = first_seconds(shared, 50);
  c.imu.insert(c.imu.begin() + 1000, c.imu[1000]);  // exact repeat
  ImuRecord back = c.imu[2001];
  back.t_s -= 0.05;  // goes backwards
  c.imu.insert(c.imu.begin() + 2002, back);
  auto run = run_ins(c.imu, c.gnss, InsConfig{}, {});
  ASSERT_TRUE(run) << run.error().message;
  EXPECT_EQ(run->stats.imu_repeats_skipped, 2);
  EXPECT_TRUE(all_finite(*run));
}

TEST(InsBadInput, ImuTimeJumps) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  Cut c = first_seconds(shared, 50);
  // A 0.2 s hole (20 samples lost) is integrated and counted.
  Cut hole = c;
  hole.imu.erase(hole.imu.begin() + 3000, hole.imu.begin() + 3019);
  auto run = run_ins(hole.imu, hole.gnss, InsConfig{}, {});
  ASSERT_TRUE(run) << run.error().message;
  EXPECT_EQ(run->stats.imu_irregular_steps, 1);
  EXPECT_TRUE(all_finite(*run));
  // A 2 s jump is beyond max_imu_gap_s: an error naming the line.
  for (std::size_t i = 3500; i < c.imu.size(); ++i) c.imu[i].t_s += 2.0;
  auto jump = run_ins(c.imu, c.gnss, InsConfig{}, {});
  ASSERT_FALSE(jump);
  EXPECT_NE(jump.error().message.find(fmt::format("IMU line {}: time jumps by 2.010 s", c.imu[3500].line)),
            std::string::npos)
      << jump.error().message;
}

TEST(InsBadInput, GnssOutOfOrderIsSortedAndCounted) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  Cut c = first_seconds(shared, 50);
  auto ref = run_ins(c.imu, c.gnss, InsConfig{}, {});
  std::swap(c.gnss[50], c.gnss[51]);
  std::swap(c.gnss[140], c.gnss[141]);
  c.gnss.push_back(c.gnss[60]);  // a duplicate at the end
  auto run = run_ins(c.imu, c.gnss, InsConfig{}, {});
  ASSERT_TRUE(ref && run);
  EXPECT_EQ(run->stats.gnss_out_of_order, 3);
  EXPECT_EQ(run->stats.gnss_duplicates, 1);
  EXPECT_DOUBLE_EQ(run->rows.back().lat_rad, ref->rows.back().lat_rad);  // same result as in order
}

TEST(InsBadInput, FloatFixesCanBeDropped) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const Cut c = first_seconds(shared, 50);
  InsConfig cfg;
  cfg.use_float_fixes = false;
  auto run = run_ins(c.imu, c.gnss, cfg, {});
  ASSERT_TRUE(run) << run.error().message;
  EXPECT_EQ(run->stats.gnss_float_dropped, 8);
  EXPECT_EQ(run->stats.gnss_float_used, 0);
}

TEST(InsBadInput, AlignmentNeedsAStaticStartAndMotion) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const Cut c = first_seconds(shared, 50);
  // Starting at 34 s: moving at once, no static data to level with.
  Cut moving;
  for (const auto& r : c.imu)
    if (r.t_s > c.imu.front().t_s + 34) moving.imu.push_back(r);
  moving.gnss = c.gnss;
  auto a = run_ins(moving.imu, moving.gnss, InsConfig{}, {});
  ASSERT_FALSE(a);
  EXPECT_NE(a.error().message.find("alignment: only"), std::string::npos) << a.error().message;
  // The first 30 s never move: no heading.
  const Cut still = first_seconds(shared, 30);
  auto b = run_ins(still.imu, still.gnss, InsConfig{}, {});
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("heading"), std::string::npos) << b.error().message;
}

TEST(InsBadInput, NonFiniteInputNeverBecomesSilentNan) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  Cut c = first_seconds(shared, 50);
  c.imu[4000].accel_m_s2.x() = std::numeric_limits<double>::infinity();
  auto run = run_ins(c.imu, c.gnss, InsConfig{}, {});
  ASSERT_FALSE(run);
  EXPECT_NE(run.error().message.find("non-finite"), std::string::npos) << run.error().message;
}

}  // namespace
}  // namespace ramanbench::calibration::ins
