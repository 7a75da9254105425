// Scenario TOML: the shipped scenarios parse; unknown keys and impossible values are errors
// naming the file, line, table and key.
#include <gtest/gtest.h>

#include "ramanbench/calibration/scenario.hpp"

using namespace ramanbench;
using namespace ramanbench::calibration;

namespace {
std::string error_of(const std::string& text) {
  auto s = parse_scenario(text, "S.toml");
  return s ? std::string("(parsed)") : s.error().message;
}
const std::string k_head = "[sensor]\ngeometry = \"butterfly\"\nT_s = 0.05\ncycle_s = 0.5\n";
}  // namespace

TEST(Scenario, ShippedScenariosParse) {
  for (const char* f : {"butterfly_drive0708.toml", "mach_zehnder_drive0708.toml", "paper_like_1100nm.toml"}) {
    auto s = read_scenario(std::string("../../assets/scenarios/") + f);
    ASSERT_TRUE(s) << f << ": " << s.error().message;
    ASSERT_TRUE(s->truth) << f;
    EXPECT_GT(s->nominal_sigma.k_eff_per_m, 0);
  }
  auto p = read_scenario("../../assets/scenarios/paper_like_1100nm.toml");
  ASSERT_TRUE(p);
  EXPECT_NEAR(4 * k_pi / p->truth->k_eff_per_m * 1e9, 1100.0, 1e-4);
}

TEST(Scenario, ValuesAndDefaults) {
  auto s = parse_scenario(k_head +
                              "axis = [0, 2, 0]\n[truth]\nrabi_frequency_hz = 40000\n[nominal]\ncontrast = 0.3\n"
                              "contrast_sigma = 0.02\n[noise]\nseed = 42\n",
                          "S.toml");
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->sensor.geometry, Geometry::butterfly);
  EXPECT_TRUE(s->sensor.axis.isApprox(Eigen::Vector3d(0, 1, 0)));          // normalised
  EXPECT_TRUE(s->sensor.launch_axis.isApprox(Eigen::Vector3d(0, 0, -1)));  // default: up
  EXPECT_TRUE(s->sensor.k_axis.isApprox(Eigen::Vector3d(-1, 0, 0)));       // axis x launch
  EXPECT_NEAR(s->truth->rabi_frequency_rad_s, k_two_pi * 40000, 1e-9);
  EXPECT_DOUBLE_EQ(s->truth->contrast, 0.3);  // truth defaults to the nominal
  EXPECT_DOUBLE_EQ(s->nominal_sigma.contrast, 0.02);
  EXPECT_EQ(s->noise.seed, 42u);
  // pi/2 pulse from the nominal Rabi frequency: Omega tau = pi/2.
  EXPECT_NEAR(s->sensor.pi2_pulse_s * s->nominal.rabi_frequency_rad_s, k_pi / 2, 1e-12);
}

TEST(Scenario, ErrorsNameKeyAndLine) {
  EXPECT_EQ(error_of(k_head + "colour = 3\n"),
            "S.toml:5: [sensor] colour: unknown key (geometry, T_s, cycle_s, "
            "launch_velocity_mps, axis, launch_axis, pi2_pulse_s, intensity_ratio, "
            "gravity_gradient_per_s2, phase_steps_rad)");
  EXPECT_NE(error_of("[sensor]\ngeometry = \"butterfly\"\nT_s = -0.05\n").find("S.toml:3: [sensor] T_s = -0.05"),
            std::string::npos);
  EXPECT_NE(error_of(k_head + "[truth]\ncontrast = 1.5\n")
                .find("S.toml:6: [truth] contrast = 1.5: outside the "
                      "physical range"),
            std::string::npos);
  EXPECT_NE(error_of(k_head + "[nominal]\nbias_rad_s_sigma = -1\n").find("[nominal] bias_rad_s_sigma"),
            std::string::npos);
  EXPECT_NE(error_of(k_head + "[truth]\nbias_rad_s_sigma = 1\n").find("[truth] bias_rad_s_sigma: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(k_head + "axis = [0, 0, 1]\nlaunch_axis = [0, 0, -1]\n").find("perpendicular"), std::string::npos);
  EXPECT_NE(error_of("[sensor]\ngeometry = \"ring\"\n").find("S.toml:2: [sensor] geometry"), std::string::npos);
  EXPECT_NE(error_of("[sensor]\nT_s = 0.1\n").find("geometry: missing"), std::string::npos);
  EXPECT_NE(
      error_of("[sensor]\ngeometry = \"butterfly\"\nT_s = 0.05\ncycle_s = 0.05\n").find("shorter than the sequence"),
      std::string::npos);
  EXPECT_NE(error_of(k_head + "[noise]\nprobability_sigma = 0\n").find("probability_sigma"), std::string::npos);
  EXPECT_NE(error_of(k_head + "[noise]\nseed = 1.5\n").find("[noise] seed"), std::string::npos);
  EXPECT_NE(error_of(k_head + "[filter]\ngate_nis = 0.5\n").find("[filter] gate_nis"), std::string::npos);
  EXPECT_NE(error_of(k_head + "[extra]\n").find("[] extra: unknown table"), std::string::npos);
  EXPECT_NE(
      error_of("[sensor]\ngeometry = \"butterfly\"\nT_s = \"long\"\n").find("S.toml:3: [sensor] T_s: must be a number"),
      std::string::npos);
  // A TOML syntax error is caught at the edge and names its line.
  EXPECT_NE(error_of(k_head + "cycle_s = = 3\n").find("S.toml:5:"), std::string::npos);
  EXPECT_FALSE(read_scenario("/nonexistent.toml"));
}
