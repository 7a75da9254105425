// The sweep report on synthetic spectra with known band heights, noise and excitation
// dependence: bands found, heights and SNRs recovered, the claim check computed from them.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "ramanbench/core/sweep/sweep_report.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::core::sweep;

namespace {

struct Band {
  double shift, height_per_mw_s, fwhm;
};

// Lorentzian bands on a 1 cm-1 grid plus Gaussian noise; the "peaks" list is what a pipeline
// would report (every band with its SNR).
SweepSpectrum make(double ex, int repeat, const std::vector<Band>& bands, double power_mw, double integration_ms,
                   double sigma, std::mt19937_64& rng, double lo = 200, double hi = 1800) {
  SweepSpectrum s;
  s.sample = "rb-film";
  s.excitation_nm = ex;
  s.repeat = repeat;
  s.power_mw = power_mw;
  s.integration_ms = integration_ms;
  s.noise_sigma = sigma;
  std::normal_distribution<double> noise(0, sigma);
  const double scale = power_mw * integration_ms * 1e-3;
  for (double x = lo; x <= hi; x += 1) {
    double y = 0;
    for (const auto& b : bands) {
      const double hw = b.fwhm / 2, d = x - b.shift;
      y += b.height_per_mw_s * scale * hw * hw / (d * d + hw * hw);
    }
    s.shift_cm1.push_back(x);
    s.corrected.push_back(y + noise(rng));
  }
  for (const auto& b : bands) {
    if (b.shift < lo || b.shift > hi) continue;
    // What a pipeline with peak fits reports: positions scatter a little, the fitted amplitude
    // carries noise of about sigma.
    const double h = b.height_per_mw_s * scale + noise(rng);
    s.peak_shifts_cm1.push_back(b.shift + 0.4 * repeat);
    s.peak_heights.push_back(h);
    s.peak_snr.push_back(h / sigma);
  }
  return s;
}

std::vector<SweepSpectrum> sweep(std::mt19937_64& rng) {
  std::vector<SweepSpectrum> v;
  for (int r = 0; r < 4; ++r) {
    v.push_back(make(325, r, {{1250, 100, 30}}, 50, 1000, 20, rng));
    v.push_back(make(735, r, {{1250, 104, 30}, {1300, 30, 30}}, 100, 500, 20, rng));
    v.push_back(make(1100, r, {{1250, 122, 30}, {1300, 40, 30}, {1600, 60, 40}}, 200, 1000, 20, rng));
  }
  return v;
}

}  // namespace

TEST(SweepReport, RecoversBandsHeightsAndTheClaim) {
  std::mt19937_64 rng(7);
  const auto spectra = sweep(rng);
  SweepOptions o;
  o.lambda_opt_nm = 780.2412;
  o.lambda_opt_used_nm = 780.241;
  auto res = analyse_sweep(spectra, o);
  ASSERT_TRUE(res) << res.error().message;
  ASSERT_EQ(res->size(), 1u);
  const SweepResult& r = res->front();
  ASSERT_EQ(r.bands_cm1.size(), 3u);
  EXPECT_NEAR(r.bands_cm1[0], 1250, 2);
  EXPECT_NEAR(r.bands_cm1[1], 1300, 2);
  EXPECT_NEAR(r.bands_cm1[2], 1600, 2);
  ASSERT_EQ(r.rows.size(), 3u);
  EXPECT_EQ(r.rows[0].excitation_nm, 325);
  EXPECT_EQ(r.rows[0].repeats, 4);
  // 1250 cm-1 at 325 nm: 100 counts/(mW s) x 50 mW x 1 s = 5000 counts, noise 20 -> SNR 250;
  // the mean of 4 repeats is within 3 sigma/2 of it.
  EXPECT_NEAR(r.rows[0].bands[0].height_counts, 5000, 30);
  EXPECT_NEAR(r.rows[0].bands[0].height_sd_counts, 20, 20);
  EXPECT_NEAR(r.rows[0].bands[0].rate_counts_per_mw_s, 100, 0.6);
  EXPECT_NEAR(r.rows[0].bands[0].snr, 250, 1.5);
  EXPECT_FALSE(r.rows[0].bands[1].detected);  // 1300 absent at 325 nm
  EXPECT_TRUE(r.rows[2].bands[2].detected);
  EXPECT_EQ(r.best_excitation_nm, 1100);  // 122 x 200 mW x 1 s / 20 = SNR 1220
  ASSERT_TRUE(r.claim.evaluated) << r.claim.why_not;
  EXPECT_NEAR(r.claim.band_cm1, 1250, 2);
  EXPECT_NEAR(r.claim.gain_vs_325_percent, 22, 1.0);
  EXPECT_NEAR(r.claim.gain_vs_735_percent, 100 * (122.0 / 104 - 1), 1.0);
  EXPECT_EQ(r.claim.verdict, Verdict::supported);  // +22 % and +17 %, each within ~1 %
  EXPECT_GT(r.claim.uncertainty_percent, 0);
  EXPECT_LT(r.claim.uncertainty_percent, 2);

  const std::string table = format_sweep_table(r);
  EXPECT_NE(table.find("<- best SNR"), std::string::npos);
  EXPECT_NE(table.find("780.2412"), std::string::npos);
  EXPECT_NE(table.find("(95 % ["), std::string::npos);
  EXPECT_NE(table.find("): supported. Supported means"), std::string::npos) << table;
}

TEST(SweepReport, ClaimNotSupportedWhenLongExcitationIsWeaker) {
  std::mt19937_64 rng(3);
  std::vector<SweepSpectrum> v;
  for (int r = 0; r < 3; ++r) {
    v.push_back(make(325, r, {{1250, 100, 30}}, 100, 1000, 10, rng));
    v.push_back(make(735, r, {{1250, 90, 30}}, 100, 1000, 10, rng));
    v.push_back(make(1100, r, {{1250, 95, 30}}, 100, 1000, 10, rng));
  }
  auto res = analyse_sweep(v, {});
  ASSERT_TRUE(res) << res.error().message;
  const ClaimCheck& c = res->front().claim;
  ASSERT_TRUE(c.evaluated);
  EXPECT_NEAR(c.gain_vs_325_percent, -5, 1);
  EXPECT_NEAR(c.gain_vs_735_percent, 100 * (95.0 / 90 - 1), 1);
  EXPECT_EQ(c.verdict, Verdict::contradicted);  // -5 % and +6 %: both intervals exclude 20 %
  EXPECT_EQ(res->front().best_excitation_nm, 325);
}

// The three verdicts at their edges: 95 % = +- 1.96 sigma, supported inside [10, 30] %,
// contradicted when 20 % lies outside.
TEST(SweepReport, VerdictsFollowTheIntervals) {
  EXPECT_EQ(claim_verdict(20, 1), Verdict::supported);
  EXPECT_EQ(claim_verdict(20, 5.1), Verdict::supported);     // [10.0, 30.0]
  EXPECT_EQ(claim_verdict(20, 5.2), Verdict::inconclusive);  // [9.8, 30.2]: holds 20, not inside
  EXPECT_EQ(claim_verdict(26, 3.5), Verdict::inconclusive);  // [19.1, 32.9]
  EXPECT_EQ(claim_verdict(28, 2), Verdict::contradicted);    // [24.1, 31.9]: excludes 20
  EXPECT_EQ(claim_verdict(35, 2), Verdict::contradicted);    // more than claimed: not "~20 %"
  EXPECT_EQ(claim_verdict(5, 3), Verdict::contradicted);     // [-0.9, 10.9]
  EXPECT_EQ(claim_verdict(5, 8), Verdict::inconclusive);     // [-10.7, 20.7]
  EXPECT_EQ(claim_verdict(20, std::nan("")), Verdict::inconclusive);
  EXPECT_EQ(to_string(Verdict::contradicted), "contradicted");
}

TEST(SweepReport, ANoisyComparisonIsInconclusive) {
  std::mt19937_64 rng(11);
  std::vector<SweepSpectrum> v;
  const double rates[3][2] = {{100, 80}, {120, 100}, {110, 130}};  // repeats far apart
  for (int r = 0; r < 2; ++r) {
    v.push_back(make(325, r, {{1250, rates[0][r], 30}}, 100, 1000, 10, rng));
    v.push_back(make(735, r, {{1250, rates[1][r], 30}}, 100, 1000, 10, rng));
    v.push_back(make(1100, r, {{1250, rates[2][r], 30}}, 100, 1000, 10, rng));
  }
  auto res = analyse_sweep(v, {});
  ASSERT_TRUE(res) << res.error().message;
  const ClaimCheck& c = res->front().claim;
  ASSERT_TRUE(c.evaluated);
  EXPECT_GT(c.uncertainty_percent, 10);
  EXPECT_EQ(c.verdict, Verdict::inconclusive) << c.gain_vs_325_percent << " +- " << c.sigma_vs_325_percent << ", "
                                              << c.gain_vs_735_percent << " +- " << c.sigma_vs_735_percent;
}

TEST(SweepReport, BandOutsideADetectorIsNotDetectedThere) {
  std::mt19937_64 rng(5);
  std::vector<SweepSpectrum> v{make(532, 0, {{520, 100, 5}, {1600, 50, 20}}, 10, 1000, 5, rng, 100, 3000),
                               make(532, 1, {{520, 100, 5}, {1600, 50, 20}}, 10, 1000, 5, rng, 100, 3000),
                               make(785, 0, {{520, 100, 5}, {1600, 50, 20}}, 10, 1000, 5, rng, 100, 1000)};
  auto res = analyse_sweep(v, {});
  ASSERT_TRUE(res) << res.error().message;
  const auto& r = res->front();
  ASSERT_EQ(r.bands_cm1.size(), 2u);
  EXPECT_TRUE(r.rows[0].bands[1].detected);
  EXPECT_FALSE(r.rows[1].bands[1].detected);  // 785 nm unit stops at 1000 cm-1
  EXPECT_EQ(r.rows[1].bands[1].snr, 0);
  EXPECT_FALSE(r.claim.evaluated);
  EXPECT_NE(r.claim.why_not.find("325"), std::string::npos);
}

TEST(SweepReport, AOneOffPeakIsASpikeNotABand) {
  std::mt19937_64 rng(9);
  auto v = sweep(rng);
  v[4].peak_shifts_cm1.push_back(640);  // one spectrum, one cosmic-ray hit
  v[4].peak_heights.push_back(3000);
  v[4].peak_snr.push_back(150);
  auto res = analyse_sweep(v, {});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->front().bands_cm1.size(), 3u);
  SweepOptions every;
  every.min_spectra_per_band = 1;
  auto all = analyse_sweep(v, every);
  ASSERT_TRUE(all);
  EXPECT_EQ(all->front().bands_cm1.size(), 4u);
}

TEST(SweepReport, BadSpectrumNamesItself) {
  std::mt19937_64 rng(1);
  auto s = make(785, 2, {{1000, 10, 10}}, 10, 100, 1, rng);
  s.noise_sigma = 0;
  auto res = analyse_sweep(std::vector{s}, {});
  ASSERT_FALSE(res);
  EXPECT_NE(res.error().message.find("'rb-film' at 785 nm, repeat 2"), std::string::npos) << res.error().message;
  EXPECT_NE(res.error().message.find("noise sigma"), std::string::npos);
}

TEST(SweepReport, WritesCsvPngAndMarkdown) {
  std::mt19937_64 rng(11);
  const auto spectra = sweep(rng);
  SweepOptions o;
  o.lambda_opt_nm = 780.24;
  o.lambda_opt_used_nm = 780.24;
  auto res = analyse_sweep(spectra, o);
  ASSERT_TRUE(res);
  test::TempDir dir;
  auto files = write_sweep_report(dir.path(), *res, spectra);
  ASSERT_TRUE(files) << files.error().message;
  ASSERT_EQ(files->size(), 3u);
  std::ifstream csv(dir.path() / "rb-film_sweep.csv");
  std::string line;
  int data_rows = 0;
  while (std::getline(csv, line))
    if (!line.empty() && line[0] != '#' && line.rfind("excitation_nm", 0) != 0) ++data_rows;
  EXPECT_EQ(data_rows, 3 * 3);  // 3 excitations x 3 bands
  EXPECT_GT(std::filesystem::file_size(dir.path() / "rb-film_sweep.png"), 10000u);
  std::ifstream md(dir.path() / "sweep_report.md");
  std::stringstream ss;
  ss << md.rdbuf();
  EXPECT_NE(ss.str().find("| 1100.000 (best) | 4 |"), std::string::npos) << ss.str();
}

#include "ramanbench/core/processing_outputs.hpp"

// The loader reads back what write_processing_outputs wrote, with the nm axis turned into
// Raman shift and the fitted amplitudes as band heights.
TEST(SweepReport, LoadsWhatTheWritersWrote) {
  spectra::Spectrum in;
  in.x_unit = spectra::XUnit::wavelength_nm;
  in.meta.excitation_nm = 785.0;
  in.meta.laser_power_mw = 80.0;
  in.meta.integration_time = std::chrono::duration<double, std::milli>(250.0);
  in.meta.sample = "rb-film";
  std::mt19937_64 rng(2);
  std::normal_distribution<double> noise(0, 3);
  for (int i = 0; i < 1024; ++i) {
    const double nm = 800 + 0.2 * i;
    const double shift = 1e7 / 785.0 - 1e7 / nm;
    const double d = (shift - 1250) / 15;
    in.x.push_back(nm);
    in.y.push_back(500 + 0.2 * i + 900 / (1 + d * d) + noise(rng));
  }
  spectra::PipelineConfig cfg;
  cfg.baseline.method = spectra::BaselineMethod::arpls;
  cfg.baseline.lam = 1e6;
  cfg.peaks.prominence_rel = 0.2;
  cfg.peaks.fit = spectra::PeakShape::lorentzian;
  auto t = core::run_timed(in, cfg);
  ASSERT_TRUE(t) << t.error().message;
  ASSERT_EQ(t->result.peaks.size(), 1u);
  test::TempDir dir;
  core::OutputOptions oo;
  oo.png = false;
  auto w = core::write_processing_outputs(dir.path(), "rb_ex785", t->result, cfg, t->timings, t->total_ms, oo);
  ASSERT_TRUE(w) << w.error().message;

  auto s = load_sweep_spectrum(dir.path() / "rb_ex785", "rb-film", 1);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->excitation_nm, 785.0);
  EXPECT_EQ(s->power_mw, 80.0);
  EXPECT_EQ(s->integration_ms, 250.0);
  EXPECT_EQ(s->noise_sigma, t->result.noise);
  ASSERT_EQ(s->shift_cm1.size(), t->result.x.size());
  EXPECT_NEAR(s->shift_cm1[10], 1e7 / 785.0 - 1e7 / t->result.x[10], 1e-9);
  EXPECT_EQ(s->corrected[10], t->result.corrected[10]);
  ASSERT_EQ(s->peak_shifts_cm1.size(), 1u);
  EXPECT_NEAR(s->peak_shifts_cm1[0], 1250, 2);
  ASSERT_TRUE(t->result.peaks[0].fit);
  EXPECT_EQ(s->peak_heights[0], t->result.peaks[0].fit->height.value);
  EXPECT_NEAR(s->peak_heights[0], 900, 30);

  auto measured = load_sweep_spectrum(dir.path() / "rb_ex785", "rb-film", 1, 61.5);
  ASSERT_TRUE(measured);
  EXPECT_EQ(measured->power_mw, 61.5);

  std::filesystem::remove(dir.path() / "rb_ex785.peaks.csv");
  auto missing = load_sweep_spectrum(dir.path() / "rb_ex785", "rb-film", 1);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("rb_ex785.peaks.csv"), std::string::npos) << missing.error().message;
}
