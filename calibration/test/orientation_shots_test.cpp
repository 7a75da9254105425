// The orientation evaluation from shots: the rate recovered from a noise-free shot is the true
// shot rate; with the nominal parameters as "calibrated" nothing improves; with the truth the
// error is the shot noise alone.
#include "ramanbench/calibration/orientation_shots.hpp"

#include <gtest/gtest.h>

#include "ramanbench/calibration/sil.hpp"

using namespace ramanbench::calibration;

namespace {
Scenario butterfly() {
  auto s = read_scenario("../../assets/scenarios/butterfly_drive0708.toml");
  EXPECT_TRUE(s) << s.error().message;
  return *s;
}
// The same scenario with no read-out noise and no laser-phase jitter.
Scenario noise_free(Scenario sc) {
  sc.noise.probability_sigma = 0;
  sc.noise.atom_number = 0;
  sc.noise.laser_phase_sigma_rad = 0;
  return sc;
}
Trajectory drive(double seconds) {
  auto t = read_trajectory_csv("../../assets/trajectories/drive0708_0-300s.csv");
  EXPECT_TRUE(t) << t.error().message;
  Trajectory cut;
  for (std::size_t i = 0; i < t->size() && t->t_s[i] - t->t_s[0] <= seconds; ++i) {
    cut.t_s.push_back(t->t_s[i]);
    cut.omega_rad_s.push_back(t->omega_rad_s[i]);
    cut.f_mps2.push_back(t->f_mps2[i]);
  }
  return cut;
}
}  // namespace

TEST(ShotOrientation, ANoiseFreeShotGivesBackItsTrueRate) {
  const Scenario sc = noise_free(butterfly());
  const auto traj = drive(60);
  auto m = simulate_measurements(traj, sc);
  ASSERT_TRUE(m);
  const SensorModel model(sc.sensor);
  double worst = 0;
  for (const Shot& s : m->shots)
    worst = std::max(worst, std::abs(recover_rate(model, *sc.truth, s) - s.input.omega_ref_rad_s));
  EXPECT_LT(worst, 1e-10);  // rad/s; the AI's own noise is ~5e-7 per shot
  // With the nominal parameters the sensor misreads its rate: the bias, and the offset and
  // contrast errors seen as phase (here -2.5e-6 rad/s, against 5.6e-7 of shot noise).
  const Shot& s = m->shots[40];
  EXPECT_GT(std::abs(recover_rate(model, sc.nominal, s) - s.input.omega_ref_rad_s), 1e-6);
  // Noise-free shots with the truth as "calibrated": no orientation error at all.
  auto exact = shot_orientation_monte_carlo(traj, sc, *sc.truth, 2);
  ASSERT_TRUE(exact) << exact.error().message;
  EXPECT_LT(exact->mean_rms_calibrated_rad, 1e-9);
  EXPECT_GT(exact->mean_rms_uncalibrated_rad, 1e-5);
  EXPECT_NEAR(exact->mean_improvement_pct, 100, 1e-3);
}

TEST(ShotOrientation, NominalAsCalibratedImprovesNothingAndTheTruthDoes) {
  const Scenario sc = butterfly();
  const auto traj = drive(120);
  auto same = shot_orientation_monte_carlo(traj, sc, sc.nominal, 5);
  ASSERT_TRUE(same) << same.error().message;
  ASSERT_EQ(same->runs.size(), 5u);
  for (const auto& r : same->runs) EXPECT_EQ(r.improvement_pct, 0.0);
  // With the truth only the shots' read-out noise remains (the laser-phase jitter, which
  // reads as a correlated rate error no calibration removes, is off here): a random walk of
  // ~5e-7 rad/s x 0.5 s per shot, far below the nominal's misreading (~2e-6 rad/s).
  Scenario quiet = sc;
  quiet.noise.laser_phase_sigma_rad = 0;
  auto best = shot_orientation_monte_carlo(traj, quiet, *sc.truth, 20);
  ASSERT_TRUE(best) << best.error().message;
  EXPECT_GT(best->mean_improvement_pct, 80);
  EXPECT_GT(best->sd_improvement_pct, 0);
  EXPECT_LT(best->mean_rms_calibrated_rad, 0.2 * best->mean_rms_uncalibrated_rad);
  Scenario no_truth = sc;
  no_truth.truth.reset();
  EXPECT_FALSE(shot_orientation_monte_carlo(traj, no_truth, sc.nominal, 1));
  EXPECT_FALSE(shot_orientation_monte_carlo(traj, sc, sc.nominal, 0));
}

// The three-axis variant: with a perfect gyro, noise-free shots and the truth as calibrated,
// every attitude error vanishes; with the nominal as calibrated the AI's error shows about its
// axis only through the attitude it feeds.
TEST(ShotOrientation, ThreeAxisIsExactWithoutErrors) {
  const Scenario sc = noise_free(butterfly());
  const auto traj = drive(60);
  auto mc = three_axis_monte_carlo(traj, sc, *sc.truth, 1, 0, 0);
  ASSERT_TRUE(mc) << mc.error().message;
  EXPECT_LT(mc->mean_rms_gyro.maxCoeff(), 1e-12);
  EXPECT_LT(mc->mean_rms_calibrated.maxCoeff(), 1e-8);
  EXPECT_GT(mc->mean_rms_uncalibrated.maxCoeff(), 1e-6);
  EXPECT_NEAR(mc->mean_improvement_pct, 100, 0.1);
  // A gyro with errors and no AI help is worse than a perfect one; runs and truth are checked.
  auto noisy = three_axis_monte_carlo(traj, sc, *sc.truth, 2, 1e-5, 1e-7);
  ASSERT_TRUE(noisy);
  EXPECT_GT(noisy->mean_rms_gyro.minCoeff(), 1e-6);
  EXPECT_FALSE(three_axis_monte_carlo(traj, sc, *sc.truth, 0, 0, 0));
}
