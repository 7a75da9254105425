// R.json as a contract: what write_result writes, read_result gives back, bit for bit; and a
// file that breaks the contract is refused naming the file and the key.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "ramanbench/calibration/result_file.hpp"
#include "ramanbench/calibration/sil.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::calibration;

namespace {

CalibrationReport short_run_report() {
  auto sc = read_scenario("../../assets/scenarios/butterfly_drive0708.toml");
  EXPECT_TRUE(sc);
  Trajectory t;
  for (int i = 0; i <= 3000; ++i) {
    t.t_s.push_back(0.01 * i);
    t.omega_rad_s.emplace_back(0.0, 0.3 * std::sin(0.3 * 0.01 * i), 0.0);
    t.f_mps2.emplace_back(0.0, 0.0, -k_g0_mps2);
  }
  auto m = simulate_measurements(t, *sc);
  EXPECT_TRUE(m);
  return make_report(run_cascade(*m, *sc), *m, *sc);
}

std::filesystem::path write_text(const test::TempDir& dir, const char* name, const char* text) {
  const auto p = dir / name;
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(ResultFile, WhatIsWrittenIsReadBack) {
  const auto rep = short_run_report();
  test::TempDir dir;
  const auto path = dir / "R.json";
  ASSERT_TRUE(write_result(path, rep));
  auto r = read_result(path);
  ASSERT_TRUE(r) << r.error().what();
  EXPECT_EQ(r->geometry, std::string(to_string(rep.geometry)));
  EXPECT_EQ(r->converged, rep.converged);
  EXPECT_EQ(r->status, std::string(to_string(rep.status)));
  EXPECT_EQ(r->reason, rep.reason);
  ASSERT_TRUE(r->eps_k && r->bias_rad_s && r->lambda_opt_nm);
  EXPECT_EQ(r->eps_k->value, rep.eps_k.value);  // nlohmann writes doubles round-trip exact
  EXPECT_EQ(r->eps_k->sigma, rep.eps_k.sigma);
  EXPECT_EQ(r->bias_rad_s->value, rep.bias_rad_s.value);
  EXPECT_EQ(r->lambda_opt_nm->value, rep.lambda_opt_nm.value);
  EXPECT_EQ(r->lambda_opt_nm->sigma, rep.lambda_opt_nm.sigma);
  EXPECT_EQ(r->lambda_plausible, rep.plausibility.plausible);
  ASSERT_EQ(r->parameters.size(), rep.parameters.size());
  for (const auto& p : rep.parameters) {
    auto v = r->parameter_value(p.name);
    auto prior = r->parameter_prior(p.name);
    ASSERT_TRUE(v && prior) << p.name;
    EXPECT_EQ(*v, p.estimate.value) << p.name;
    EXPECT_EQ(*prior, p.prior_value) << p.name;
  }
}

TEST(ResultFile, MissingKeysAreNamedByTheirFirstAbsentPart) {
  test::TempDir dir;
  auto r = read_result(
      write_text(dir, "a.json", R"({"geometry": "butterfly", "parameters": {"bias_rad_s": {"value": 1}}})"));
  ASSERT_TRUE(r) << r.error().what();
  EXPECT_FALSE(r->eps_k);
  EXPECT_FALSE(r->converged);
  EXPECT_TRUE(r->lambda_plausible);
  EXPECT_NE(r->missing_key("eps_k").message.find("a.json: missing key 'eps_k'"), std::string::npos);
  EXPECT_NE(r->parameter_value("k_eff_per_m").error().message.find("missing key 'parameters.k_eff_per_m'"),
            std::string::npos);
  EXPECT_NE(r->parameter_prior("bias_rad_s").error().message.find("missing key 'parameters.bias_rad_s.prior'"),
            std::string::npos);
  EXPECT_EQ(*r->parameter_value("bias_rad_s"), 1.0);
  auto none = read_result(write_text(dir, "b.json", "{}"));
  ASSERT_TRUE(none);
  EXPECT_NE(none->parameter_value("bias_rad_s").error().message.find("missing key 'parameters'"), std::string::npos);
}

TEST(ResultFile, ABrokenContractIsRefusedNamingTheKey) {
  test::TempDir dir;
  const std::pair<const char*, const char*> cases[] = {
      {R"({"eps_k": {"value": 1e-6}})", "missing key 'eps_k.sigma'"},
      {R"({"eps_k": {"value": "x", "sigma": 1}})", "key 'eps_k.value' is not a finite number"},
      {R"({"lambda_opt_nm": 780})", "key 'lambda_opt_nm' is not an object"},
      {R"({"converged": "yes"})", "key 'converged' is not true or false"},
      {R"({"geometry": 3})", "key 'geometry' is not a string"},
      {R"({"parameters": {"k_eff_per_m": {"prior": 5}}})", "key 'parameters.k_eff_per_m.prior' is not an object"},
      {R"([1, 2])", "not a calibration result"},
      {R"({"geometry": )", "not JSON"},
  };
  int i = 0;
  for (const auto& [text, want] : cases) {
    const auto name = "bad" + std::to_string(i++) + ".json";
    auto r = read_result(write_text(dir, name.c_str(), text));
    ASSERT_FALSE(r) << text;
    EXPECT_NE(r.error().message.find(name + ": "), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(want), std::string::npos) << r.error().message;
  }
  EXPECT_FALSE(read_result(dir / "absent.json"));
}
