// Operator settings persist between runs: what is saved is loaded back; a missing file keeps
// the defaults; a broken or foreign file is a one-line error or ignored keys, never a crash.
#include <gtest/gtest.h>

#include "ramanbench/platform/settings.hpp"
#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/test_support.hpp"

namespace gui = ramanbench::gui;
namespace platform = ramanbench::platform;

TEST(Settings, RoundTrip) {
  ramanbench::test::TempDir dir;
  gui::UiState a;
  a.uri = "sim:wasatch-785";
  a.power_mw = 321.5f;
  a.wavelength_nm = 780.25;
  a.integration_ms = 250;
  a.accumulations = 4;
  a.display_unit = ramanbench::spectra::XUnit::wavelength_nm;
  a.show_dark = true;
  a.processing.baseline_lambda_log10 = 6.5;
  a.processing.peak_threshold_sigma = 12.5;
  a.plan_path = "/tmp/plan.toml";
  const auto path = dir / "sub" / "gui.json";
  ASSERT_TRUE(platform::save_settings(path, a));
  gui::UiState b;
  ASSERT_TRUE(platform::load_settings(path, b));
  EXPECT_EQ(b.uri, a.uri);
  EXPECT_EQ(b.power_mw, a.power_mw);
  EXPECT_EQ(b.wavelength_nm, a.wavelength_nm);
  EXPECT_EQ(b.integration_ms, a.integration_ms);
  EXPECT_EQ(b.accumulations, 4);
  EXPECT_EQ(b.display_unit, a.display_unit);
  EXPECT_TRUE(b.show_dark);
  EXPECT_EQ(b.processing, a.processing);
  EXPECT_EQ(b.plan_path, a.plan_path);
}

TEST(Settings, MissingFileKeepsDefaultsAndBadFilesAreErrorsOrIgnored) {
  ramanbench::test::TempDir dir;
  gui::UiState s;
  EXPECT_TRUE(platform::load_settings(dir / "none.json", s));
  EXPECT_EQ(s.uri, gui::UiState{}.uri);
  ASSERT_TRUE(ramanbench::write_file_atomic(dir / "bad.json", "{not json"));
  const auto r = platform::load_settings(dir / "bad.json", s);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("bad.json"), std::string::npos);
  ASSERT_TRUE(ramanbench::write_file_atomic(dir / "odd.json", R"({"power_mw": "loud", "accumulations": 3, "x": 1})"));
  ASSERT_TRUE(platform::load_settings(dir / "odd.json", s));
  EXPECT_EQ(s.power_mw, gui::UiState{}.power_mw);  // wrong type: default kept
  EXPECT_EQ(s.accumulations, 3);
}

TEST(Settings, DefaultPathFollowsXdgConfigHome) {
  setenv("XDG_CONFIG_HOME", "/tmp/xdg-test", 1);
  EXPECT_EQ(platform::default_settings_path(), "/tmp/xdg-test/ramanbench/gui.json");
  unsetenv("XDG_CONFIG_HOME");
}
