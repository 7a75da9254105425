// The filter on the real drive 0708 excerpt: runs end to end, and the error against the
// withheld RTK fixes at the end of simulated GNSS outages stays below bounds measured with
// the outage sweeps of INS.md (10 s: median 1.2 m, max 3.8 m; 30 s: median 3.1 m, max 39 m
// with the vehicle constraint; 10 s free-inertial: median 1.8 m, max 7.0 m).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ramanbench/calibration/ins/ins_outage_eval.hpp"
#include "ramanbench/test_support.hpp"

namespace ramanbench::calibration::ins {
namespace {

struct Drive {
  std::vector<ImuRecord> imu;
  std::vector<GnssEpoch> gnss;
};

// Parsed once per test program: the file is 30 000 lines.
const Drive& load(const std::filesystem::path& shared) {
  static const Drive d = [&] {
    const auto dir = shared / "data/ins/rtklibexplorer_drive0708";
    auto imu = read_imu_text(dir / "imu_drive0708_0-300s.txt");
    auto gnss = read_rtklib_pos(dir / "gnss_drive0708_0-300s.pos");
    EXPECT_TRUE(imu) << imu.error().message;
    EXPECT_TRUE(gnss) << gnss.error().message;
    return Drive{imu ? *imu : std::vector<ImuRecord>{}, gnss ? *gnss : std::vector<GnssEpoch>{}};
  }();
  return d;
}

struct Summary {
  ErrorStats horizontal;
  double worst_speed_err_m_s = 0;
};

Summary outages_in_one_run(const Drive& d, const InsConfig& cfg, double duration_s, double spacing_s) {
  std::vector<Outage> outages;
  for (double s = 60; s + duration_s <= 295; s += spacing_s) outages.push_back({s, duration_s});
  auto run = run_ins(d.imu, d.gnss, cfg, outages, InsRunOptions{false});
  EXPECT_TRUE(run) << run.error().message;
  if (!run) return {};
  std::vector<double> h;
  Summary s;
  for (const auto& r : outage_results(*run, outages)) {
    EXPECT_TRUE(r.valid) << r.outage.start_s;
    h.push_back(r.horizontal_err_m);
    s.worst_speed_err_m_s = std::max(s.worst_speed_err_m_s, r.speed_err_m_s);
  }
  s.horizontal = error_stats(h);
  std::printf("%.0f s outages x %d: horizontal median %.2f m, max %.2f m; worst speed error %.2f m/s\n", duration_s,
              s.horizontal.n, s.horizontal.median, s.horizontal.max, s.worst_speed_err_m_s);
  return s;
}

TEST(InsDrive, RunsOnTheShippedExcerpt) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const Drive& d = load(shared);
  ASSERT_EQ(d.imu.size(), 30000u);
  ASSERT_EQ(d.gnss.size(), 1200u);
  auto run = run_ins(d.imu, d.gnss, InsConfig{}, {});
  ASSERT_TRUE(run) << run.error().message;
  EXPECT_EQ(run->rows.size(), 30000u);
  const auto& s = run->stats;
  // About 25 s static at the start (README); the car reaches 3 m/s about 39 s in.
  EXPECT_NEAR(s.static_end_t_s - run->t_first_imu_tag_s, 33.6, 1.0);
  EXPECT_NEAR(s.heading_t_s - run->t_first_imu_tag_s, 38.9, 1.0);
  EXPECT_EQ(s.gnss_float_used, 8);
  // With cm-level fixes the position NIS is a consistency check of R and the process noise.
  EXPECT_GT(s.nis_pos_mean, 1.0);
  EXPECT_LT(s.nis_pos_mean, 6.0);
  // The static-start gyro mean (README: 0.17 deg/s on z) is what the filter keeps for z.
  EXPECT_NEAR(run->rows.back().gyro_bias_rad_s.z(), -3.0e-3, 0.5e-3);
  for (const auto& r : run->rows) ASSERT_TRUE(r.euler_rad.allFinite() && std::isfinite(r.lat_rad));
}

TEST(InsDrive, OutageErrorsWithVehicleConstraint) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const Drive& d = load(shared);
  const Summary s10 = outages_in_one_run(d, InsConfig{}, 10, 30);
  EXPECT_EQ(s10.horizontal.n, 8);
  EXPECT_LT(s10.horizontal.median, 2.5);
  EXPECT_LT(s10.horizontal.max, 6.0);
  EXPECT_LT(s10.worst_speed_err_m_s, 1.5);
  const Summary s30 = outages_in_one_run(d, InsConfig{}, 30, 50);
  EXPECT_LT(s30.horizontal.median, 10.0);
  EXPECT_LT(s30.horizontal.max, 50.0);
}

TEST(InsDrive, FreeInertialOutageErrors) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const Drive& d = load(shared);
  InsConfig cfg;
  cfg.nhc_sigma_m_s = 0;
  const Summary s10 = outages_in_one_run(d, cfg, 10, 30);
  EXPECT_LT(s10.horizontal.median, 4.0);
  EXPECT_LT(s10.horizontal.max, 10.0);
}

}  // namespace
}  // namespace ramanbench::calibration::ins
