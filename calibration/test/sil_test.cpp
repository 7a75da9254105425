// The SIL generator: deterministic per seed, noise of the stated size, the commanded phase
// at mid-fringe plus the modulation step, and trajectory errors reported.
#include <gtest/gtest.h>

#include <cmath>

#include "ramanbench/calibration/sil.hpp"

using namespace ramanbench;
using namespace ramanbench::calibration;

namespace {
Trajectory wiggle(double seconds) {
  // The check run of docs/calibration.md, "Validation": a 2e-3 rad/s rate wiggle of 20 s period, 100 Hz.
  Trajectory t;
  for (int i = 0; i <= static_cast<int>(seconds * 100); ++i) {
    const double ts = 0.01 * i;
    t.t_s.push_back(ts);
    t.omega_rad_s.emplace_back(0.0, 2e-3 * std::sin(k_two_pi * ts / 20), 2e-3 * std::sin(k_two_pi * ts / 20));
    t.f_mps2.emplace_back(0.0, 0.0, -k_g0_mps2);
  }
  return t;
}
Scenario scenario() {
  auto s = read_scenario("../../assets/scenarios/butterfly_drive0708.toml");
  EXPECT_TRUE(s) << s.error().message;
  return *s;
}
}  // namespace

TEST(Sil, DeterministicPerSeed) {
  const auto traj = wiggle(30);
  Scenario sc = scenario();
  auto a = simulate_measurements(traj, sc), b = simulate_measurements(traj, sc);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(format_measurements_csv(*a), format_measurements_csv(*b));
  sc.noise.seed += 1;
  auto c = simulate_measurements(traj, sc);
  ASSERT_TRUE(c);
  EXPECT_NE(format_measurements_csv(*a), format_measurements_csv(*c));
  EXPECT_EQ(a->shots.size(), 60u);  // one every 0.5 s while a whole 2T sequence fits
  EXPECT_DOUBLE_EQ(a->shots[3].input.t_s, 1.5);
}

TEST(Sil, NoiseHasTheStatedSize) {
  const auto traj = wiggle(600);
  Scenario sc = scenario();
  sc.noise.laser_phase_sigma_rad = 0;
  sc.noise.probability_sigma = 2e-3;
  sc.noise.atom_number = 1e5;
  auto m = simulate_measurements(traj, sc);
  ASSERT_TRUE(m);
  const SensorModel model(sc.sensor);
  double sum = 0, sum2 = 0, expect = 0;
  for (const auto& s : m->shots) {
    const double p = model.probability(*sc.truth, s.input);
    const double r = s.probability - p;
    sum += r;
    sum2 += r * r;
    expect += 4e-6 + p * (1 - p) / 1e5;
  }
  const double n = static_cast<double>(m->shots.size());
  EXPECT_NEAR(sum / n, 0.0, 4 * std::sqrt(expect / n) / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum2 / n), std::sqrt(expect / n), 0.08 * std::sqrt(expect / n));  // 1200 shots: ~2 % std
}

TEST(Sil, CommandedPhaseSteersToMidFringe) {
  const auto traj = wiggle(10);
  const Scenario sc = scenario();
  const SensorModel model(sc.sensor);
  for (std::size_t k = 0; k < 8; ++k) {
    ShotInput in = shot_input_at(traj, sc.sensor, 0.5 * static_cast<double>(k));
    in.commanded_phase_rad = commanded_phase(model, sc.nominal, in, k);
    EXPECT_GE(in.commanded_phase_rad, 0.0);
    EXPECT_LT(in.commanded_phase_rad, k_two_pi);
    // With the nominal parameters the total phase is pi/2 plus the step, modulo 2 pi.
    const double expect = 0.5 * k_pi + sc.sensor.phase_steps_rad[k % 4];
    EXPECT_NEAR(std::remainder(model.phase_rad(sc.nominal, in) - expect, k_two_pi), 0.0, 1e-9);
  }
}

TEST(Sil, NeedsTruthAndAFullSequence) {
  Scenario sc = scenario();
  Trajectory tiny;
  tiny.t_s = {0, 0.01};
  tiny.omega_rad_s = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  tiny.f_mps2 = tiny.omega_rad_s;
  auto short_run = simulate_measurements(tiny, sc);
  ASSERT_FALSE(short_run);
  EXPECT_NE(short_run.error().message.find("shorter than one sequence"), std::string::npos);
  sc.truth.reset();
  EXPECT_FALSE(simulate_measurements(wiggle(5), sc));
}

TEST(Sil, NormalSourceMoments) {
  NormalSource n(99);
  double s = 0, s2 = 0;
  const int count = 200000;
  for (int i = 0; i < count; ++i) {
    const double x = n.next();
    s += x;
    s2 += x * x;
  }
  EXPECT_NEAR(s / count, 0.0, 0.01);
  EXPECT_NEAR(s2 / count, 1.0, 0.01);
}

// --reference: the shots record the reference's rates while the atoms follow the trajectory;
// a reference equal to the trajectory changes nothing.
TEST(Sil, ShotsCarryTheReferenceWhileTheAtomsFollowTheTruth) {
  const auto traj = wiggle(30);
  const Scenario sc = scenario();
  auto plain = simulate_measurements(traj, sc);
  auto same = simulate_measurements(traj, sc, &traj);
  ASSERT_TRUE(plain && same);
  EXPECT_EQ(format_measurements_csv(*plain), format_measurements_csv(*same));
  Trajectory off = traj;
  for (auto& w : off.omega_rad_s) w += Eigen::Vector3d(0, 1e-6, 0);  // along the sensing axis (body y)
  auto shifted = simulate_measurements(traj, sc, &off);
  ASSERT_TRUE(shifted);
  ASSERT_EQ(shifted->shots.size(), plain->shots.size());
  for (std::size_t k = 0; k < plain->shots.size(); ++k)
    EXPECT_NEAR(shifted->shots[k].input.omega_ref_rad_s - plain->shots[k].input.omega_ref_rad_s, 1e-6, 1e-12) << k;
  // The probabilities differ: the world is the same, but the bench commands its phase from
  // the reference it believes.
  EXPECT_NE(shifted->shots[5].probability, plain->shots[5].probability);
  // A reference that misses the trajectory's time is an error naming it.
  Trajectory late = traj;
  for (auto& t : late.t_s) t += 1000;
  auto none = simulate_measurements(traj, sc, &late);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("reference: covers"), std::string::npos) << none.error().message;
}

// A gyro of given quality: white noise of the stated ARW and a bias walk, seeded.
TEST(Sil, GyroErrorsHaveTheStatedSize) {
  const auto traj = wiggle(400);
  const Trajectory noisy = with_gyro_errors(traj, 1e-4, 0, 3);
  double sum2 = 0;
  for (std::size_t i = 0; i < traj.size(); ++i) sum2 += std::pow(noisy.omega_rad_s[i][0] - traj.omega_rad_s[i][0], 2);
  const double sigma = std::sqrt(sum2 / static_cast<double>(traj.size()));
  EXPECT_NEAR(sigma, 1e-4 / std::sqrt(0.01), 0.03 * 1e-3);  // ARW / sqrt(dt), 40 001 samples
  const Trajectory walked = with_gyro_errors(traj, 0, 1e-6, 3);
  const double end = walked.omega_rad_s.back()[1] - traj.omega_rad_s.back()[1];
  EXPECT_LT(std::abs(end), 5 * 1e-6 * std::sqrt(400.0));
  EXPECT_GT(std::abs(end), 0.0);
  EXPECT_EQ(with_gyro_errors(traj, 1e-4, 1e-6, 3).omega_rad_s[100],
            with_gyro_errors(traj, 1e-4, 1e-6, 3).omega_rad_s[100]);
}
