// The noise-scale estimator and its gate: the gate against Student-t quantiles (computed
// independently by numerical integration of the t density), the estimator against a known
// scale, and the cascade never reading the world's [noise].
#include "ramanbench/calibration/noise_scale.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ramanbench/calibration/cascade.hpp"
#include "ramanbench/calibration/scenario.hpp"
#include "ramanbench/calibration/sil.hpp"
#include "ramanbench/calibration/report.hpp"

#include <nlohmann/json.hpp>
#include "ramanbench/calibration/trajectory.hpp"

using namespace ramanbench::calibration;

// t_{nu}^2 at the two-sided tail probability of chi2(1) > 9 (0.0026998), by bisection on a
// numerically integrated t density: nu 5 -> 30.328, 10 -> 15.657, 30 -> 10.695, 100 -> 9.466.
TEST(AdaptiveNisGate, FollowsTheStudentTQuantile) {
  EXPECT_NEAR(adaptive_nis_gate(9.0, 100), 9.4664, 0.005 * 9.4664);
  EXPECT_NEAR(adaptive_nis_gate(9.0, 30), 10.695, 0.01 * 10.695);
  EXPECT_NEAR(adaptive_nis_gate(9.0, 10), 15.657, 0.04 * 15.657);
  EXPECT_GE(adaptive_nis_gate(9.0, 5), 0.95 * 30.328);  // wider, never much narrower, when young
  EXPECT_NEAR(adaptive_nis_gate(9.0, 1e9), 9.0, 1e-6);
  EXPECT_GT(adaptive_nis_gate(9.0, 1), adaptive_nis_gate(9.0, 5));
}

TEST(NoiseScaleEstimator, RecoversAKnownScaleWithAnHonestSigma) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n01;
  for (double truth : {0.1, 1.0, 9.0}) {
    NoiseScaleEstimator est(1.0, 5);
    const double r0 = 2e-6;
    for (int k = 0; k < 4000; ++k) {
      const double hph = r0 * 50.0 * std::exp(-k / 100.0);  // a filter that converges
      const double y = n01(rng) * std::sqrt(hph + truth * r0);
      est.add(y, hph, r0, est.scale());
    }
    EXPECT_NEAR(est.scale(), truth, 4 * est.scale_sigma()) << truth;
    EXPECT_NEAR(est.scale_sigma() / est.scale(), std::sqrt(2.0 / 4000), 0.2 * std::sqrt(2.0 / 4000)) << truth;
    EXPECT_NEAR(est.sigma_ratio(), std::sqrt(truth), 4 * est.sigma_ratio_sigma()) << truth;
  }
  NoiseScaleEstimator prior_only(1.0, 5);
  EXPECT_EQ(prior_only.scale(), 1.0);
  EXPECT_NEAR(prior_only.scale_sigma(), std::sqrt(2.0 / 5), 1e-12);
}

// The filter's noise is its [filter] assumption: changing the world's [noise] table (with the
// same measurements) changes nothing in the estimate.
TEST(NoiseScaleEstimator, TheCascadeNeverReadsTheWorldsNoise) {
  auto sc = read_scenario("../../assets/scenarios/butterfly_drive0708.toml");
  ASSERT_TRUE(sc) << sc.error().message;
  auto traj = read_trajectory_csv("../../assets/trajectories/drive0708_0-300s.csv");
  ASSERT_TRUE(traj) << traj.error().message;
  Trajectory cut;
  for (std::size_t i = 0; i < traj->size() && traj->t_s[i] - traj->t_s[0] <= 60; ++i) {
    cut.t_s.push_back(traj->t_s[i]);
    cut.omega_rad_s.push_back(traj->omega_rad_s[i]);
    cut.f_mps2.push_back(traj->f_mps2[i]);
  }
  auto m = simulate_measurements(cut, *sc);
  ASSERT_TRUE(m);
  const CascadeResult a = run_cascade(*m, *sc);
  Scenario other = *sc;
  other.noise.probability_sigma *= 7;
  other.noise.atom_number = 3;
  other.noise.laser_phase_sigma_rad = 0.5;
  const CascadeResult b = run_cascade(*m, other);
  ASSERT_EQ(a.value.size(), b.value.size());
  EXPECT_EQ(a.value.back(), b.value.back());
  EXPECT_EQ(a.sigma.back(), b.sigma.back());
  EXPECT_EQ(a.noise_scale, b.noise_scale);
}

// R.json reports the scale with its sigma, and a warning once it leaves [0.7, 1.4].
TEST(NoiseScaleEstimator, ReportCarriesTheScaleAndWarnsOutsideItsBand) {
  auto sc = read_scenario("../../assets/scenarios/butterfly_drive0708.toml");
  ASSERT_TRUE(sc) << sc.error().message;
  auto traj = read_trajectory_csv("../../assets/trajectories/drive0708_0-300s.csv");
  ASSERT_TRUE(traj);
  for (double mismatch : {1.0, 2.0}) {
    Scenario world = *sc;
    world.noise.probability_sigma = sc->filter.assumed_noise.probability_sigma * mismatch;
    world.noise.atom_number = sc->filter.assumed_noise.atom_number / (mismatch * mismatch);
    auto m = simulate_measurements(*traj, world);
    ASSERT_TRUE(m);
    const CascadeResult r = run_cascade(*m, *sc);
    const auto j = nlohmann::json::parse(report_json(make_report(r, *m, *sc)));
    const auto& ns = j["consistency"]["noise_scale"];
    EXPECT_NEAR(ns["value"].get<double>(), mismatch, 4 * ns["sigma"].get<double>()) << mismatch;
    EXPECT_EQ(ns["assumed"]["probability_sigma"].get<double>(), 1e-3);
    EXPECT_EQ(j.contains("warnings"), mismatch > 1.4) << j.dump();
    if (mismatch > 1.4) {
      EXPECT_NE(j["warnings"][0].get<std::string>().find("times the [filter] assumption"), std::string::npos);
    }
  }
}
