// Plan validation: a good plan loads with the values it states; each bad plan of the table
// is refused with an error naming the file, the line and the key; reachability is checked
// against a laser identity; every shipped plan in assets/plans loads.
#include <gtest/gtest.h>

#include <fstream>

#include "ramanbench/core/batch/plan.hpp"
#include "ramanbench/spectra/reference_standards.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::core::batch;

namespace {

std::filesystem::path assets_dir() { return test::test_data_dir().parent_path().parent_path() / "assets"; }

const char* k_good = R"(# a comment
[plan]
name = "good"

[instruments]
laser = "sim:laser"
spectrometer = "sim:usb2000plus?sample=polystyrene"

[acquisition]
integration_ms = 20
accumulations = 3
dark_frames = 2
throwaway_frames = 1
laser_warmup_ms = 250
repeat_delay_ms = 5

[[sample]]
name = "PS-1"
excitation_nm = [785, 790.5]
power_mw = 50
repeats = 3

[[sample]]
name = "Si"
excitation_nm = 780
power_mw = 20
integration_ms = 5

[processing.baseline]
method = "asls"
lam = 1e6

[output]
formats = ["csv", "json"]
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

instruments::LaserIdentity laser_770_800() {
  instruments::LaserIdentity id;
  id.model = "RBL-1";
  id.max_power_mw = 500;
  id.tune_min_nm = 770;
  id.tune_max_nm = 800;
  return id;
}

}  // namespace

TEST(BatchPlan, GoodPlanLoadsWithItsValues) {
  auto p = load_plan_text(k_good, "good.toml");
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_EQ(p->name, "good");
  EXPECT_EQ(p->instruments.laser_uri, "sim:laser");
  ASSERT_EQ(p->instruments.spectrometers.size(), 1u);
  EXPECT_EQ(p->acquisition.integration_ms, 20);
  EXPECT_EQ(p->acquisition.accumulations, 3);
  EXPECT_EQ(p->acquisition.dark_frames, 2);
  EXPECT_EQ(p->acquisition.laser_warmup.count(), 250);
  ASSERT_EQ(p->samples.size(), 2u);
  EXPECT_EQ(p->samples[0].excitations.size(), 2u);
  EXPECT_DOUBLE_EQ(p->samples[0].excitations[1].wavelength_nm, 790.5);
  EXPECT_EQ(p->samples[1].integration_ms, 5);
  EXPECT_EQ(p->processing.baseline.method, spectra::BaselineMethod::asls);
  EXPECT_TRUE(p->output.csv && p->output.json);
  EXPECT_FALSE(p->output.jcamp || p->output.png);
  const auto steps = plan_steps(*p);
  ASSERT_EQ(steps.size(), 2u * 3u + 1u);
  EXPECT_EQ(steps[0].stem, "PS-1_ex785.00nm_r001");
  EXPECT_EQ(steps[5].stem, "PS-1_ex790.50nm_r003");
  EXPECT_EQ(steps[6].stem, "Si_ex780.00nm_r001");
  EXPECT_TRUE(check_reachable(*p, laser_770_800()));
}

TEST(BatchPlan, HashIgnoresCommentsAndInstrumentsButNotWhatIsTaken) {
  auto a = load_plan_text(k_good, "a.toml");
  auto b = load_plan_text(
      replace(replace(k_good, "# a comment", "# another"), "sim:laser", "modbus-tcp://127.0.0.1:1502"), "b.toml");
  auto c = load_plan_text(replace(k_good, "repeats = 3", "repeats = 4"), "c.toml");
  auto d = load_plan_text(replace(k_good, "lam = 1e6", "lam = 1e5"), "d.toml");
  ASSERT_TRUE(a && b && c && d);
  EXPECT_EQ(a->hash, b->hash);
  EXPECT_NE(a->hash, c->hash);
  EXPECT_NE(a->hash, d->hash);
}

struct BadPlan {
  std::string from, to;
  int line;           // expected line in the message
  std::string key;    // expected key
  std::string words;  // expected explanation
};

TEST(BatchPlan, EveryBadPlanNamesFileLineAndKey) {
  const std::vector<BadPlan> table = {
      {"name = \"good\"", "name = \"good\"\ncolour = 3", 4, "plan.colour", "unknown key"},
      {"integration_ms = 20", "integration_ms = \"20\"", 10, "acquisition.integration_ms", "expected a number"},
      {"integration_ms = 20", "integration_ms = -1", 10, "acquisition.integration_ms", "out of range"},
      {"accumulations = 3", "accumulations = 0", 11, "acquisition.accumulations", "out of range"},
      {"dark_frames = 2", "dark_frames = 2.5", 12, "acquisition.dark_frames", ""},
      {"laser_warmup_ms = 250", "laser_warmup_ms = -5", 14, "acquisition.laser_warmup_ms", "out of range"},
      {"repeat_delay_ms = 5", "repeat_delay_ms = 5\nwarmup = 1", 16, "acquisition.warmup", "unknown key"},
      {"excitation_nm = [785, 790.5]", "excitation_nm = [785, \"blue\"]", 19, "excitation_nm", "\"calibrated\""},
      {"excitation_nm = [785, 790.5]", "excitation_nm = [785, \"calibrated\"]", 19, "excitation_nm", "[calibration]"},
      {"excitation_nm = [785, 790.5]", "excitation_nm = [785, 785]", 19, "excitation_nm", "twice"},
      {"excitation_nm = [785, 790.5]", "excitation_nm = [100]", 19, "excitation_nm", "out of range"},
      {"power_mw = 50", "power_mw = 0", 20, "power_mw", "out of range"},
      {"power_mw = 50", "power_mw = true", 20, "power_mw", "expected a number"},
      {"repeats = 3", "repeats = 0", 21, "repeats", "out of range"},
      {"name = \"PS-1\"", "name = \"P S/1\"", 18, "name", "names files"},
      {"name = \"Si\"", "name = \"PS-1\"", 24, "name", "twice"},
      {"method = \"asls\"", "method = \"nope\"", 30, "baseline.method", ""},
      {"lam = 1e6", "lamb = 1e6", 31, "lamb", "unknown key"},
      {"formats = [\"csv\", \"json\"]", "formats = [\"csv\", \"xls\"]", 34, "output.formats", "unknown format"},
      {"laser = \"sim:laser\"", "lazer = \"sim:laser\"", 6, "instruments.lazer", "unknown key"},
  };
  for (const auto& b : table) {
    const auto text = replace(k_good, b.from, b.to);
    auto p = load_plan_text(text, "bad.toml");
    ASSERT_FALSE(p) << b.to;
    const auto& m = p.error().message;
    EXPECT_NE(m.find("bad.toml:" + std::to_string(b.line) + ":"), std::string::npos) << b.to << " -> " << m;
    EXPECT_NE(m.find(b.key), std::string::npos) << b.to << " -> " << m;
    EXPECT_NE(m.find(b.words), std::string::npos) << b.to << " -> " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(BatchPlan, MissingPiecesAreNamed) {
  auto no_inst = load_plan_text("[[sample]]\nname = \"a\"\nexcitation_nm = 785\npower_mw = 1\n", "x.toml");
  ASSERT_FALSE(no_inst);
  EXPECT_NE(no_inst.error().message.find("instruments"), std::string::npos) << no_inst.error().message;
  auto no_sample = load_plan_text("[instruments]\nlaser = \"sim:laser\"\nspectrometer = \"sim:usb4000\"\n", "x.toml");
  ASSERT_FALSE(no_sample);
  EXPECT_NE(no_sample.error().message.find("no [[sample]]"), std::string::npos) << no_sample.error().message;
  auto syntax = load_plan_text("[instruments\nlaser = 1\n", "syn.toml");
  ASSERT_FALSE(syntax);
  EXPECT_NE(syntax.error().message.find("syn.toml:1"), std::string::npos) << syntax.error().message;
}

TEST(BatchPlan, UnreachableWavelengthAndPowerAreErrorsWithTheirLine) {
  auto p = load_plan_text(replace(k_good, "excitation_nm = [785, 790.5]", "excitation_nm = [785, 1100]"), "r.toml");
  ASSERT_TRUE(p) << p.error().message;
  auto r = check_reachable(*p, laser_770_800());
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("r.toml:19: key 'sample[0].excitation_nm'"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("770 ... 800 nm"), std::string::npos) << r.error().message;
  auto q = load_plan_text(replace(k_good, "power_mw = 50", "power_mw = 900"), "q.toml");
  ASSERT_TRUE(q);
  auto rq = check_reachable(*q, laser_770_800());
  ASSERT_FALSE(rq);
  EXPECT_NE(rq.error().message.find("q.toml:20: key 'sample[0].power_mw'"), std::string::npos) << rq.error().message;
  EXPECT_NE(rq.error().message.find("500 mW"), std::string::npos) << rq.error().message;
}

TEST(BatchPlan, CalibratedTakesLambdaOptAndTheNearestReachableWithAWarning) {
  test::TempDir dir;
  {
    std::ofstream r(dir / "R.json");
    r << R"({"converged": true, "status": "converged", "lambda_opt_nm": {"value": 780.241245, "sigma": 0.00012},
            "lambda_plausible": true})";
    std::ofstream far(dir / "far.json");
    far << R"({"converged": true, "lambda_opt_nm": {"value": 1099.99974, "sigma": 0.00026}, "lambda_plausible": false,
              "lambda_plausible_reason": "29 % from Rb-87 D2"})";
    std::ofstream bad(dir / "bad.json");
    bad << R"({"converged": false, "status": "diverged", "lambda_opt_nm": {"value": 700, "sigma": 9}})";
  }
  const auto with = [&](const std::string& file) {
    return replace(replace(k_good, "excitation_nm = [785, 790.5]", "excitation_nm = [785, \"calibrated\"]"), "[output]",
                   "[calibration]\nresult = \"" + file + "\"\n\n[output]");
  };
  auto p = load_plan_text(with("R.json"), "c.toml", dir.path());
  ASSERT_TRUE(p) << p.error().message;
  const auto& ex = p->samples[0].excitations[1];
  EXPECT_TRUE(ex.calibrated);
  EXPECT_DOUBLE_EQ(ex.requested_nm, 780.241245);
  ASSERT_TRUE(check_reachable(*p, laser_770_800()));
  EXPECT_DOUBLE_EQ(p->samples[0].excitations[1].wavelength_nm, 780.241245);
  EXPECT_TRUE(p->warnings.empty());

  auto f = load_plan_text(with("far.json"), "c.toml", dir.path());
  ASSERT_TRUE(f) << f.error().message;
  ASSERT_TRUE(check_reachable(*f, laser_770_800()));
  EXPECT_DOUBLE_EQ(f->samples[0].excitations[1].wavelength_nm, 800.0);
  ASSERT_EQ(f->warnings.size(), 2u);  // implausible, and not reachable
  EXPECT_NE(f->warnings[1].find("nearest reachable 800.000 nm"), std::string::npos) << f->warnings[1];

  auto b = load_plan_text(with("bad.json"), "c.toml", dir.path());
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("calibration.result"), std::string::npos) << b.error().message;
  EXPECT_NE(b.error().message.find("did not converge"), std::string::npos) << b.error().message;
  auto missing = load_plan_text(with("nope.json"), "c.toml", dir.path());
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("nope.json"), std::string::npos) << missing.error().message;
}

TEST(BatchPlan, SpectrometerByExcitationRange) {
  const std::string text = R"([instruments]
laser = "sim:laser"
spectrometer = "sim:usb2000plus"
[[instruments.spectrometers]]
uri = "sim:usb4000"
min_excitation_nm = 300
max_excitation_nm = 600
[[sample]]
name = "a"
excitation_nm = [325, 785]
power_mw = 10
)";
  auto p = load_plan_text(text, "s.toml");
  ASSERT_TRUE(p) << p.error().message;
  const auto steps = plan_steps(*p);
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(spectrometer_for(*p, steps[0]), "sim:usb4000");
  EXPECT_EQ(spectrometer_for(*p, steps[1]), "sim:usb2000plus");
}

TEST(BatchPlan, EveryShippedPlanLoads) {
  auto standards = spectra::load_reference_standards(assets_dir() / "calibration" / "reference_standards.json");
  ASSERT_TRUE(standards) << standards.error().message;
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(assets_dir() / "plans")) {
    if (e.path().extension() != ".toml") continue;
    auto p = load_plan(e.path(), *standards);
    EXPECT_TRUE(p) << e.path() << ": " << (p ? "" : p.error().message);
    if (p) {
      EXPECT_FALSE(plan_steps(*p).empty()) << e.path();
    }
    ++n;
  }
  EXPECT_GE(n, 3);
}
