// The pipeline: TOML parsing with named errors, stage order, agreement with the reference
// outputs when run end to end, and batch == one at a time.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/pipeline.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::spectra;

namespace {

std::vector<ReferenceStandard> standards() {
  auto s = load_reference_standards(test::test_data_dir() / "../../assets/calibration/reference_standards.json");
  EXPECT_TRUE(s) << (s ? "" : s.error().message);
  return s ? *s : std::vector<ReferenceStandard>{};
}

Result<PipelineConfig> parse(std::string_view text) {
  auto doc = ConfigDocument::parse(text, "pipe.toml");
  if (!doc) return tl::unexpected(doc.error());
  const auto st = standards();
  return parse_pipeline((*doc)->root(), st);
}

Spectrum synthetic(double scale, std::size_t n = 800) {
  Spectrum s;
  s.x_unit = XUnit::raman_shift_cm1;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = 200.0 + static_cast<double>(i) * 2.0;
    const double base = 300 + 0.2 * x + 2e-5 * x * x;
    double peaks = 0;
    for (double c : {620.9, 1001.4, 1031.8, 1602.3}) peaks += 1000.0 / (1.0 + std::pow((x - c) / 4.0, 2));
    s.x.push_back(x);
    s.y.push_back(scale * (base + peaks) + 5.0 * std::sin(0.7 * static_cast<double>(i)));
  }
  return s;
}

}  // namespace

TEST(Pipeline, ParsesEveryStage) {
  auto c = parse(R"(
[despike]
threshold = 5.0
[xaxis]
standard = "polystyrene"
[crop]
min = 300
max = 1800
[smooth]
method = "savgol"
window = 9
order = 2
[baseline]
method = "asls"
lam = 1e7
p = 0.005
[normalize]
method = "max"
[peaks]
prominence_rel = 0.05
distance = 3
[fit]
profile = "lorentzian"
)");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_DOUBLE_EQ(c->despike->threshold, 5.0);
  EXPECT_EQ(c->standard->name, "polystyrene");
  EXPECT_EQ(c->crop->second, 1800);
  EXPECT_EQ(c->smooth.method, SmoothMethod::savgol);
  EXPECT_EQ(c->baseline.method, BaselineMethod::asls);
  EXPECT_DOUBLE_EQ(*c->baseline.p, 0.005);
  EXPECT_EQ(c->normalize->method, NormalizeMethod::max);
  EXPECT_DOUBLE_EQ(*c->peaks.prominence_rel, 0.05);
  EXPECT_EQ(*c->peaks.fit, PeakShape::lorentzian);
}

TEST(Pipeline, BadValuesNameFileLineAndKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"[baseline]\nlam = -1\n", "pipe.toml:2: key 'baseline.lam': must be > 0"},
      {"[baseline]\np = 1.5\n", "pipe.toml:2: key 'baseline.p': must be in (0, 1)"},
      {"[baseline]\nmethod = \"fancy\"\n", "key 'baseline.method'"},
      {"[baseline]\nlamda = 10\n", "pipe.toml:2: key 'baseline.lamda': unknown key"},
      {"[smooth]\nwindow = 10\n", "key 'smooth.window': must be odd"},
      {"[smooth]\nwindow = 5\norder = 5\n", "key 'smooth.order': must be less than window"},
      {"[xaxis]\nstandard = \"unobtainium\"\n", "key 'xaxis.standard'"},
      {"[crop]\nmin = 10\nmax = 5\n", "key 'crop.max'"},
      {"[peaks]\nwlen = 1\n", "key 'peaks.wlen': must be > 1"},
      {"[peaks]\nprominence = 3\nprominence_rel = 0.1\n", "not both"},
      {"[fancy]\n", "pipe.toml:1: key 'fancy': unknown key"},
  };
  for (const auto& [text, expected] : cases) {
    auto c = parse(text);
    ASSERT_FALSE(c) << text;
    EXPECT_NE(c.error().message.find(expected), std::string::npos) << c.error().message;
  }
}

TEST(Pipeline, StagesRunInOrderAndAreRecorded) {
  PipelineConfig c;
  c.despike = DespikeParams{};
  c.crop = std::pair{300.0, 1700.0};
  c.smooth = {SmoothMethod::savgol, 7, 2};
  c.normalize = NormalizeParams{};
  c.peaks.prominence_rel = 0.05;
  c.peaks.fit = PeakShape::lorentzian;
  std::vector<std::string> seen;
  auto r = run_pipeline(synthetic(1.0), c, [&](std::string_view stage, bool begin) {
    if (begin) seen.emplace_back(stage);
  });
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(seen, (std::vector<std::string>{"despike", "crop", "smooth", "baseline", "normalize", "peaks", "fit"}));
  EXPECT_EQ(r->applied.size(), 7u);
  EXPECT_EQ(r->output.meta.processing, r->applied);
  EXPECT_GE(r->x.front(), 300.0);
  EXPECT_LE(r->x.back(), 1700.0);
  EXPECT_EQ(r->x.size(), r->raw.size());
  // The four Lorentzians come back at their centres.
  ASSERT_EQ(r->peaks.size(), 4u);
  const double centres[] = {620.9, 1001.4, 1031.8, 1602.3};
  for (std::size_t k = 0; k < 4; ++k) {
    ASSERT_TRUE(r->peaks[k].fit);
    EXPECT_NEAR(r->peaks[k].fit->center.value, centres[k], 0.3) << k;
  }
  EXPECT_DOUBLE_EQ(*std::max_element(r->corrected.begin(), r->corrected.end()), 1.0);
}

TEST(Pipeline, BatchEqualsOneAtATime) {
  PipelineConfig c;
  std::vector<Spectrum> in{synthetic(1.0), synthetic(1.7), synthetic(0.4)};
  auto batch = run_pipeline_batch(in, c);
  ASSERT_TRUE(batch) << batch.error().message;
  for (std::size_t i = 0; i < in.size(); ++i) {
    auto one = run_pipeline(in[i], c);
    ASSERT_TRUE(one);
    const auto& b = (*batch)[i];
    EXPECT_EQ(b.baseline_info.iterations, one->baseline_info.iterations);
    EXPECT_EQ(b.baseline_info.converged, one->baseline_info.converged);
    const double range =
        *std::max_element(in[i].y.begin(), in[i].y.end()) - *std::min_element(in[i].y.begin(), in[i].y.end());
    for (std::size_t k = 0; k < b.baseline.size(); ++k) ASSERT_NEAR(b.baseline[k], one->baseline[k], 1e-9 * range);
    ASSERT_EQ(b.peaks.size(), one->peaks.size());
    for (std::size_t k = 0; k < b.peaks.size(); ++k) EXPECT_EQ(b.peaks[k].index, one->peaks[k].index);
  }
}

TEST(Pipeline, BadInputIsAnErrorNamingTheStage) {
  Spectrum s = synthetic(1.0);
  s.y[10] = std::nan("");
  auto r = run_pipeline(s, {});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("input"), std::string::npos);
  PipelineConfig c;
  c.dark = std::vector<double>(5, 0.0);
  r = run_pipeline(synthetic(1.0), c);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message.rfind("dark:", 0), 0u) << r.error().message;
  c = {};
  c.smooth = {SmoothMethod::savgol, 2001, 3};  // longer than the spectrum
  r = run_pipeline(synthetic(1.0), c);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message.rfind("smooth:", 0), 0u) << r.error().message;
}

// End to end on the reference spectra: the default pipeline (arpls, peaks with prominence
// 0.02 x range of the corrected signal) reproduces pybaselines + scipy.
TEST(Pipeline, DefaultPipelineReproducesTheReferenceOnEverySpectrum) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  int checked = 0;
  for (const auto& e : std::filesystem::directory_iterator(shared / "data/raman/reference")) {
    if (e.path().extension() != ".json") continue;
    const auto j = nlohmann::json::parse(*read_file(e.path()));
    Spectrum s;
    s.x_unit = XUnit::raman_shift_cm1;
    s.x = j["x"].get<std::vector<double>>();
    s.y = j["y"].get<std::vector<double>>();
    PipelineConfig c;
    c.peaks.prominence_rel = 0.02;
    auto r = run_pipeline(s, c);
    ASSERT_TRUE(r) << e.path() << ": " << r.error().message;
    const auto& ref = j["baselines"]["arpls"];
    EXPECT_EQ(r->baseline_info.iterations, ref["n_iter"].get<int>()) << e.path();
    const auto base = ref["baseline"].get<std::vector<double>>();
    const double range = *std::max_element(s.y.begin(), s.y.end()) - *std::min_element(s.y.begin(), s.y.end());
    double worst = 0;
    for (std::size_t i = 0; i < base.size(); ++i) worst = std::max(worst, std::abs(base[i] - r->baseline[i]));
    EXPECT_LE(worst, 1e-8 * range) << e.path();
    const auto idx = j["peaks"]["index"].get<std::vector<std::size_t>>();
    ASSERT_EQ(r->peaks.size(), idx.size()) << e.path();
    for (std::size_t k = 0; k < idx.size(); ++k) EXPECT_EQ(r->peaks[k].index, idx[k]) << e.path();
    ++checked;
  }
  EXPECT_EQ(checked, 31);
}
