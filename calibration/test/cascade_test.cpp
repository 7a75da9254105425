// The cascade against the simulator's truth: Monte Carlo runs with truths drawn from the
// priors, both geometries, several seeds (every estimate within 3 sigma in >= 95 % of runs;
// mean NIS inside its 95 % bounds), and the failures that must be reported as such: fringe
// ambiguity, a wrong nominal k_eff, the paper's 1100 nm.
#include <gtest/gtest.h>

#include <cmath>
#include <fmt/core.h>

#include "ramanbench/calibration/cascade.hpp"
#include "ramanbench/calibration/report.hpp"
#include "ramanbench/calibration/sil.hpp"

using namespace ramanbench;
using namespace ramanbench::calibration;

namespace {
// `seconds` of the shipped drive_0708 trajectory from `start_s` (the first 25 s are static).
const Trajectory& drive(double seconds, double start_s = 0) {
  static const Trajectory full = [] {
    auto t = read_trajectory_csv("../../assets/trajectories/drive0708_0-300s.csv");
    EXPECT_TRUE(t) << t.error().message;
    return t ? *t : Trajectory{};
  }();
  static Trajectory cut;
  cut = Trajectory{};
  for (std::size_t i = 0; i < full.size() && full.t_s[i] - full.t_s[0] <= start_s + seconds; ++i) {
    if (full.t_s[i] - full.t_s[0] < start_s) continue;
    cut.t_s.push_back(full.t_s[i]);
    cut.omega_rad_s.push_back(full.omega_rad_s[i]);
    cut.f_mps2.push_back(full.f_mps2[i]);
  }
  return cut;
}

Scenario scenario(const char* file) {
  auto s = read_scenario(std::string("../../assets/scenarios/") + file);
  EXPECT_TRUE(s) << s.error().message;
  return *s;
}

// A truth drawn from the scenario's priors (seeded); phi_L's mean stays nominal unless drawn.
ModelParams<double> draw_truth(const Scenario& sc, std::uint64_t seed, bool draw_phase) {
  NormalSource draw(seed);
  auto v = to_file_units(sc.nominal);
  const auto s = to_file_units(sc.nominal_sigma);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] += s[i] * draw.next();
  ModelParams<double> truth = from_file_units(v);
  if (!draw_phase) truth.laser_phase_rad = sc.nominal.laser_phase_rad;
  return truth;
}

struct MonteCarlo {
  int runs = 0, converged = 0, nis_inside = 0, scale_within_25pct = 0;
  std::vector<double> scales;
  std::array<int, 12> inside{};
  double nis_sum = 0;
  std::size_t nis_shots = 0;
};

MonteCarlo monte_carlo(const char* file, int runs, double seconds, double noise_mismatch = 1.0,
                       bool draw_phase = false) {
  const Trajectory& traj = drive(seconds);
  MonteCarlo mc;
  for (int run = 0; run < runs; ++run) {
    Scenario sc = scenario(file);
    // The world's read-out noise is `noise_mismatch` times (in standard deviation) what the
    // filter assumes; the filter is told nothing of it.
    sc.noise.probability_sigma = sc.filter.assumed_noise.probability_sigma * noise_mismatch;
    sc.noise.atom_number = sc.filter.assumed_noise.atom_number / (noise_mismatch * noise_mismatch);
    sc.noise.seed = static_cast<std::uint64_t>(100 + run);
    // Unless drawn, phi_L's mean is the nominal one; its jitter is simulated either way.
    const ModelParams<double> truth = draw_truth(sc, static_cast<std::uint64_t>(9000 + run), draw_phase);
    sc.truth = truth;
    auto m = simulate_measurements(traj, sc);
    EXPECT_TRUE(m);
    const CascadeResult r = run_cascade(*m, sc);
    ++mc.runs;
    if (r.status == CascadeStatus::converged) ++mc.converged;
    if (r.mean_nis >= r.nis_bounds.first && r.mean_nis <= r.nis_bounds.second) ++mc.nis_inside;
    mc.scales.push_back(r.noise_scale);
    if (std::abs(r.noise_scale - noise_mismatch) <= 0.25 * noise_mismatch) ++mc.scale_within_25pct;
    mc.nis_sum += r.mean_nis * static_cast<double>(r.updated + r.gated);
    mc.nis_shots += r.updated + r.gated;
    const auto tv = to_file_units(truth);
    for (std::size_t i = 0; i < tv.size(); ++i) {
      const double sig = r.sigma.back()[i];
      if (r.status != CascadeStatus::diverged && std::abs(r.value.back()[i] - tv[i]) <= 3 * sig) ++mc.inside[i];
    }
  }
  return mc;
}

void expect_accurate(const MonteCarlo& mc, const char* what) {
  for (std::size_t i = 0; i < mc.inside.size(); ++i)
    EXPECT_GE(mc.inside[i], static_cast<int>(std::ceil(0.95 * mc.runs)))
        << what << ": " << k_parameter_names[i] << " within 3 sigma in " << mc.inside[i] << " of " << mc.runs
        << " runs";
  EXPECT_GE(mc.nis_inside, static_cast<int>(std::ceil(0.9 * mc.runs))) << what << ": runs with mean NIS in bounds";
  const auto pooled = chi2_mean_bounds(static_cast<double>(mc.nis_shots), 1.0);
  const double mean = mc.nis_sum / static_cast<double>(mc.nis_shots);
  // Shots are not independent across a cascade's own estimates, so allow 3 % around the
  // pooled chi-square bounds; the per-run test above is the strict one.
  EXPECT_GT(mean, pooled.first - 0.03) << what;
  EXPECT_LT(mean, pooled.second + 0.03) << what;
  EXPECT_GE(mc.converged, static_cast<int>(std::ceil(0.9 * mc.runs))) << what;
}
}  // namespace

TEST(CascadeMonteCarlo, ButterflyOnDrive0708) {
  expect_accurate(monte_carlo("butterfly_drive0708.toml", 40, 300), "butterfly");
}

TEST(CascadeMonteCarlo, MachZehnderOnDrive0708) {
  expect_accurate(monte_carlo("mach_zehnder_drive0708.toml", 40, 300), "mach-zehnder");
}

// Noise the filter does not know (issue 17): the world's read-out noise a third of, equal to
// and three times the assumption. The adaptive R finds it: k_eff and the bias within 3 sigma
// in >= 95 % of 100 runs per case, and the estimated scale within 25 % of the true ratio.
void expect_honest_under_mismatch(const char* file, const char* what) {
  for (double mismatch : {1.0 / 3.0, 1.0, 3.0}) {
    const MonteCarlo mc = monte_carlo(file, 100, 300, mismatch);
    const std::string label = fmt::format("{} at {:.2f}x noise", what, mismatch);
    for (std::size_t i : {std::size_t{0}, std::size_t{11}})
      EXPECT_GE(mc.inside[i], 95) << label << ": " << k_parameter_names[i] << " within 3 sigma in " << mc.inside[i]
                                  << " of " << mc.runs << " runs";
    EXPECT_GE(mc.scale_within_25pct, 95) << label << ": noise scale within 25 % in " << mc.scale_within_25pct << " of "
                                         << mc.runs;
    double mean = 0;
    for (double v : mc.scales) mean += v / static_cast<double>(mc.scales.size());
    ::testing::Test::RecordProperty(fmt::format("{}_mismatch_{:.2f}_mean_scale", what, mismatch),
                                    fmt::format("{:.4f}", mean));
    ::testing::Test::RecordProperty(fmt::format("{}_mismatch_{:.2f}_keff_inside", what, mismatch), mc.inside[0]);
    ::testing::Test::RecordProperty(fmt::format("{}_mismatch_{:.2f}_bias_inside", what, mismatch), mc.inside[11]);
  }
}

TEST(CascadeMonteCarlo, ButterflyUnderNoiseMismatch) {
  expect_honest_under_mismatch("butterfly_drive0708.toml", "butterfly");
}

TEST(CascadeMonteCarlo, MachZehnderUnderNoiseMismatch) {
  expect_honest_under_mismatch("mach_zehnder_drive0708.toml", "mach-zehnder");
}

// A true laser phase that is not the nominal one, drawn within its prior, on top of the jitter
// (issue 17, item 2): the bias and k_eff stay within 3 sigma in >= 95 % of 100 runs, so the
// bias/phase separation holds on this drive; the final phase/bias correlation is recorded.
// The phi_L state is the instantaneous phase (mean plus jitter), so its own coverage against
// the constant mean is lower (the last jitter is not in its sigma) and is recorded, not asserted.
TEST(CascadeMonteCarlo, UnknownLaserPhaseKeepsTheBiasApart) {
  for (const char* file : {"butterfly_drive0708.toml", "mach_zehnder_drive0708.toml"}) {
    const MonteCarlo mc = monte_carlo(file, 100, 300, 1.0, true);
    EXPECT_GE(mc.inside[0], 95) << file << ": k_eff within 3 sigma in " << mc.inside[0] << " of " << mc.runs;
    EXPECT_GE(mc.inside[11], 95) << file << ": bias within 3 sigma in " << mc.inside[11] << " of " << mc.runs;
    ::testing::Test::RecordProperty(fmt::format("{}_bias_inside", file), mc.inside[11]);
    ::testing::Test::RecordProperty(fmt::format("{}_keff_inside", file), mc.inside[0]);
    ::testing::Test::RecordProperty(fmt::format("{}_phase_mean_inside", file), mc.inside[4]);
  }
}

// A reference that is not the truth (issue 17, item 3): the shots carry the truth's rates plus
// a gyro's errors, angle random walk 3e-7 rad/sqrt(s) (~1e-6 rad/s per 0.1 s butterfly shot,
// twice the AI's own rate noise) and a bias random walk of 1e-7 rad/s/sqrt(s). With the error
// modelled in [filter], k_eff and the bias stay within 3 sigma in >= 95 % of 100 runs; without
// it the coverage is recorded (61 and 50 when written).
TEST(CascadeMonteCarlo, ImperfectReferenceIsModelled) {
  const Trajectory& traj = drive(300);
  const double arw = 3e-7, walk = 1e-7;
  for (bool modelled : {true, false}) {
    int keff_in = 0, bias_in = 0, runs = 0;
    double sigma_sum = 0;
    for (int run = 0; run < 100; ++run) {
      Scenario sc = scenario("butterfly_drive0708.toml");
      sc.noise.seed = static_cast<std::uint64_t>(300 + run);
      const ModelParams<double> truth = draw_truth(sc, static_cast<std::uint64_t>(7000 + run), false);
      sc.truth = truth;
      const Trajectory ref = with_gyro_errors(traj, arw, walk, static_cast<std::uint64_t>(5000 + run));
      if (modelled) {
        // Per shot: the white error averaged over the 0.1 s sequence.
        sc.filter.reference_rate_sigma_rad_s = arw / std::sqrt(0.1);
        sc.filter.reference_bias_walk_rad_s_per_sqrt_s = walk;
      }
      auto m = simulate_measurements(traj, sc, &ref);
      ASSERT_TRUE(m);
      const CascadeResult r = run_cascade(*m, sc);
      ++runs;
      const auto tv = to_file_units(truth);
      if (r.status != CascadeStatus::diverged && std::abs(r.value.back()[0] - tv[0]) <= 3 * r.sigma.back()[0])
        ++keff_in;
      if (r.status != CascadeStatus::diverged && std::abs(r.value.back()[11] - tv[11]) <= 3 * r.sigma.back()[11])
        ++bias_in;
      sigma_sum += r.sigma.back()[11];
    }
    const std::string what = modelled ? "modelled" : "unmodelled";
    ::testing::Test::RecordProperty(what + "_keff_inside", keff_in);
    ::testing::Test::RecordProperty(what + "_bias_inside", bias_in);
    ::testing::Test::RecordProperty(what + "_mean_bias_sigma", fmt::format("{:.3g}", sigma_sum / runs));
    if (modelled) {
      EXPECT_GE(keff_in, 95) << "k_eff within 3 sigma in " << keff_in << " of " << runs;
      EXPECT_GE(bias_in, 95) << "bias within 3 sigma in " << bias_in << " of " << runs;
    }
  }
}

TEST(Cascade, ShippedScenarioConvergesNearTruth) {
  const Scenario sc = scenario("butterfly_drive0708.toml");
  auto m = simulate_measurements(drive(300), sc);
  ASSERT_TRUE(m);
  const CascadeResult r = run_cascade(*m, sc);
  const CalibrationReport rep = make_report(r, *m, sc);
  EXPECT_TRUE(rep.converged) << rep.reason;
  EXPECT_EQ(r.shots.size(), 600u);
  EXPECT_LT(std::abs(rep.k_eff_per_m.value - sc.truth->k_eff_per_m), 3 * rep.k_eff_per_m.sigma);
  EXPECT_LT(rep.k_eff_per_m.sigma / rep.k_eff_per_m.value, 1e-6);  // from 1e-5 prior to sub-ppm
  EXPECT_LT(rep.bias_rad_s.sigma, 0.2 * sc.nominal_sigma.bias_rad_s);
  EXPECT_TRUE(rep.plausibility.plausible) << rep.plausibility.reason;
  EXPECT_NEAR(rep.lambda_opt_nm.value, 4 * k_pi / sc.truth->k_eff_per_m * 1e9, 3 * rep.lambda_opt_nm.sigma);
}

TEST(Cascade, FringeAmbiguityIsReportedNotEstimated) {
  // A prior 1000x wider than the shipped one, and the run starts while driving (no gentle
  // static start to learn k_eff from): the predicted phase is uncertain by more than a
  // quarter fringe, so the shots cannot be used.
  Scenario sc = scenario("butterfly_drive0708.toml");
  sc.nominal_sigma.k_eff_per_m = 1e-2 * sc.nominal.k_eff_per_m;
  sc.truth->k_eff_per_m = sc.nominal.k_eff_per_m * (1 + 4e-3);
  auto m = simulate_measurements(drive(120, 100), sc);
  ASSERT_TRUE(m);
  const CascadeResult r = run_cascade(*m, sc);
  const CalibrationReport rep = make_report(r, *m, sc);
  EXPECT_EQ(r.status, CascadeStatus::fringe_ambiguity) << r.reason;
  EXPECT_FALSE(rep.converged);
  EXPECT_GT(r.ambiguous, r.shots.size() / 100);
  EXPECT_NE(r.reason.find("ambiguous"), std::string::npos);
}

TEST(Cascade, WrongNominalWithATightPriorIsDetected) {
  // The nominal k_eff is 30 prior sigmas off: the innovations blow through the gate.
  Scenario sc = scenario("mach_zehnder_drive0708.toml");
  sc.truth->k_eff_per_m = sc.nominal.k_eff_per_m * (1 + 6e-4);
  auto m = simulate_measurements(drive(120), sc);
  ASSERT_TRUE(m);
  const CascadeResult r = run_cascade(*m, sc);
  EXPECT_NE(r.status, CascadeStatus::converged);
  EXPECT_FALSE(make_report(r, *m, sc).converged);
  EXPECT_FALSE(r.reason.empty());
}

TEST(Cascade, PaperLike1100nmIsFoundAndFlagged) {
  const Scenario sc = scenario("paper_like_1100nm.toml");
  auto m = simulate_measurements(drive(120), sc);
  ASSERT_TRUE(m);
  const CascadeResult r = run_cascade(*m, sc);
  const CalibrationReport rep = make_report(r, *m, sc);
  EXPECT_TRUE(rep.converged) << rep.reason;
  EXPECT_NEAR(rep.lambda_opt_nm.value, 1100.0, 3 * rep.lambda_opt_nm.sigma + 1e-3);
  EXPECT_FALSE(rep.plausibility.plausible);
  EXPECT_NE(rep.plausibility.reason.find("far from any Rb line"), std::string::npos);
  // From the Rb-87 D2 prior the same measurements never give a confident 1100 nm.
  Scenario d2 = sc;
  d2.nominal.k_eff_per_m = k_nominal_k_eff_per_m;
  d2.nominal_sigma.k_eff_per_m = 1e-5 * k_nominal_k_eff_per_m;
  const CascadeResult r2 = run_cascade(*m, d2);
  EXPECT_NE(r2.status, CascadeStatus::converged)
      << "noise scale " << r2.noise_scale << " mean NIS " << r2.mean_nis << " gated " << r2.gated;
}

TEST(Cascade, CouplingModesAgreeOnKeff) {
  Scenario sc = scenario("butterfly_drive0708.toml");
  auto m = simulate_measurements(drive(120), sc);
  ASSERT_TRUE(m);
  const CascadeResult schmidt = run_cascade(*m, sc);
  sc.filter.coupling = Coupling::consider;
  const CascadeResult consider = run_cascade(*m, sc);
  // k_eff is EKF2's own, well-observed state: both couplings find it within their sigmas.
  EXPECT_NEAR(schmidt.value.back()[0], consider.value.back()[0], 3 * schmidt.sigma.back()[0]);
  // Dropping the cross-covariance can only make the bias look better known than it is.
  EXPECT_LE(consider.sigma.back()[11], schmidt.sigma.back()[11] * 1.0001);
}
