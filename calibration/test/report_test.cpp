// The report: wavelength from k_eff, the plausibility rule, the sensitivity ratios of
// docs/calibration.md, "Sensitivity", and R.json carrying every field the issue lists.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ramanbench/calibration/report.hpp"
#include "ramanbench/calibration/sil.hpp"

using namespace ramanbench;
using namespace ramanbench::calibration;

TEST(Report, PlausibilityRule) {
  const FilterConfig f;
  const auto d2 = judge_wavelength(780.2412, 1e-7, 1e-6, f);
  EXPECT_TRUE(d2.plausible);
  EXPECT_EQ(d2.reason, "consistent with nominal");
  const auto off = judge_wavelength(780.24, 5e-5, 1e-6, f);
  EXPECT_TRUE(off.plausible);
  EXPECT_TRUE(off.reason.empty());
  const auto paper = judge_wavelength(1100.0, 11423973.0 / k_nominal_k_eff_per_m - 1, 1e-6, f);
  EXPECT_FALSE(paper.plausible);
  EXPECT_NE(paper.reason.find("-29"), std::string::npos) << paper.reason;  // 29 % below D2
  EXPECT_NE(paper.reason.find("111.7 THz red"), std::string::npos)
      << paper.reason;  // C5, docs/calibration.md, "The paper's claims"
  EXPECT_FALSE(judge_wavelength(780.5, 2e-4, 1e-6, f).plausible);
}

TEST(Report, SensitivityRatios) {
  const double k_nom = k_nominal_k_eff_per_m, k_hat = k_nom * (1 - 0.29);
  const auto mz = sensitivity_of(Geometry::mach_zehnder, k_nom, k_hat, 10, 0.1, 0.3, 9.80665, 0.5, 1e-3);
  const auto bf = sensitivity_of(Geometry::butterfly, k_nom, k_hat, 10, 0.1, 0.3, 9.80665, 0.5, 1e-3);
  // Every inertial term is linear in k_eff: all ratios are 1 + eps_k (C4).
  EXPECT_NEAR(mz.rate_rad_per_rad_s.ratio, 0.71, 1e-12);
  EXPECT_NEAR(mz.inertial_rad.ratio, 0.71, 1e-12);
  EXPECT_NEAR(bf.rate_rad_per_rad_s.ratio, 0.71, 1e-12);
  EXPECT_NEAR(bf.inertial_rad.ratio, 0.71, 1e-12);
  // docs/calibration.md, "Scale factors and rate noise", at T = 100 ms: 9.66e4 and 7.90e4 rad per rad/s, noise 7.3e-9 / 9.0e-9.
  EXPECT_NEAR(mz.rate_rad_per_rad_s.nominal, 9.66e4, 0.01e4);
  EXPECT_NEAR(bf.rate_rad_per_rad_s.nominal, 7.90e4, 0.01e4);
  EXPECT_NEAR(mz.rate_noise_rad_s_per_sqrt_hz.nominal, 7.3e-9, 0.05e-9);
  EXPECT_NEAR(bf.rate_noise_rad_s_per_sqrt_hz.nominal, 9.0e-9, 0.05e-9);
  // S_4p / S_MZ = g T / (4 v) (C7): 0.82 at T = 100 ms, v = 0.3 m/s.
  EXPECT_NEAR(bf.rate_rad_per_rad_s.nominal / mz.rate_rad_per_rad_s.nominal, 9.80665 * 0.1 / 1.2, 1e-12);
}

TEST(Report, JsonHasTheIssueFields) {
  auto sc = read_scenario("../../assets/scenarios/butterfly_drive0708.toml");
  ASSERT_TRUE(sc);
  Trajectory t;
  for (int i = 0; i <= 6000; ++i) {
    t.t_s.push_back(0.01 * i);
    t.omega_rad_s.emplace_back(0.0, 0.3 * std::sin(0.3 * 0.01 * i), 0.0);  // turns make k_eff observable
    t.f_mps2.emplace_back(0.0, 0.0, -k_g0_mps2);
  }
  auto m = simulate_measurements(t, *sc);
  ASSERT_TRUE(m);
  const auto r = run_cascade(*m, *sc);
  const auto rep = make_report(r, *m, *sc);
  const auto j = nlohmann::json::parse(report_json(rep));
  for (const char* key : {"k_eff_per_m", "lambda_opt_nm", "bias_rad_s"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_TRUE(j[key].contains("value") && j[key].contains("sigma")) << key;
  }
  EXPECT_TRUE(j["lambda_plausible"].is_boolean());
  EXPECT_TRUE(j["converged"].is_boolean());
  EXPECT_NEAR(j["lambda_opt_nm"]["value"].get<double>(), 4 * k_pi / j["k_eff_per_m"]["value"].get<double>() * 1e9,
              1e-9);
  for (auto name : k_parameter_names) {
    const auto& p = j["parameters"][std::string(name)];
    EXPECT_TRUE(p.contains("value") && p.contains("sigma") && p.contains("converged_at_s")) << name;
    EXPECT_TRUE(j["truth"][std::string(name)].contains("error_sigmas")) << name;
  }
  for (const char* g : {"mach_zehnder", "butterfly"}) {
    const auto& s = j["sensitivity"][g];
    EXPECT_TRUE(s["rate_scale_factor_rad_per_rad_s"].contains("ratio")) << g;
    EXPECT_TRUE(s["rate_noise_rad_s_per_sqrt_hz"].contains("nominal")) << g;
  }
  const auto& c = j["consistency"];
  EXPECT_TRUE(c.contains("mean_nis") && c.contains("gated_fraction"));
  EXPECT_EQ(c["nis_bounds_95"].size(), 2u);
  EXPECT_EQ(c["shots"].get<std::size_t>(), m->shots.size());
  ASSERT_TRUE(c.contains("final_nees"));  // the scenario has a truth
  EXPECT_GT(c["final_nees"].get<double>(), 0.0);
  EXPECT_NEAR(c["final_nees_bounds_95"][0].get<double>(), 4.40, 0.05);  // chi2(12) 2.5 %
  EXPECT_NEAR(c["final_nees_bounds_95"][1].get<double>(), 23.34, 0.1);  // chi2(12) 97.5 %
  // The k_eff prior sigma is 1e-5; a converged run must say when k_eff converged.
  EXPECT_TRUE(j["parameters"]["k_eff_per_m"]["calibrated"].get<bool>());
  EXPECT_TRUE(j["parameters"]["k_eff_per_m"]["converged_at_s"].is_number());
  // The butterfly's a_k has no effect: reported as not calibrated, with no convergence time.
  EXPECT_FALSE(j["parameters"]["residual_acceleration_mps2"]["calibrated"].get<bool>());
  EXPECT_TRUE(j["parameters"]["residual_acceleration_mps2"]["converged_at_s"].is_null());
}
