// analyse_sweep: bands clustered from the detected peaks, their height and SNR per excitation
// (mean and spread over repeats), the best excitation by SNR and the paper's 1100 nm claim.
#include <algorithm>
#include <cmath>
#include <fmt/core.h>
#include <optional>

#include "ramanbench/core/sweep/sweep_report.hpp"

namespace ramanbench::core::sweep {
namespace {

constexpr double k_same_excitation_nm = 0.05;

Result<void> check_spectrum(const SweepSpectrum& s) {
  const auto bad = [&](std::string_view why) {
    return fail(Errc::invalid_argument, fmt::format("sweep: spectrum of '{}' at {} nm, repeat {}: {}", s.sample,
                                                    s.excitation_nm, s.repeat, why));
  };
  if (s.shift_cm1.empty() || s.shift_cm1.size() != s.corrected.size()) return bad("x and y sizes differ or are empty");
  if (!(s.noise_sigma > 0) || !std::isfinite(s.noise_sigma)) return bad("noise sigma must be > 0");
  if (!(s.power_mw > 0)) return bad("laser power must be > 0 mW");
  if (!(s.integration_ms > 0)) return bad("integration time must be > 0 ms");
  if (!(s.excitation_nm > 0)) return bad("excitation wavelength must be > 0 nm");
  if (s.peak_shifts_cm1.size() != s.peak_snr.size() || s.peak_shifts_cm1.size() != s.peak_heights.size())
    return bad("peak positions, heights and SNRs differ in number");
  return {};
}

// Greedy 1-D clustering of the detected peak positions; a band is a cluster's median.
std::vector<double> cluster_bands(std::span<const SweepSpectrum* const> spectra, const SweepOptions& o) {
  std::vector<std::pair<double, std::size_t>> pos;  // position, spectrum
  for (std::size_t k = 0; k < spectra.size(); ++k)
    for (std::size_t i = 0; i < spectra[k]->peak_shifts_cm1.size(); ++i)
      if (spectra[k]->peak_snr[i] >= o.detect_snr) pos.emplace_back(spectra[k]->peak_shifts_cm1[i], k);
  std::sort(pos.begin(), pos.end());
  std::vector<double> bands;
  std::size_t start = 0;
  for (std::size_t i = 1; i <= pos.size(); ++i) {
    if (i == pos.size() || pos[i].first - pos[i - 1].first > o.band_tolerance_cm1) {
      std::vector<std::size_t> who;
      for (std::size_t j = start; j < i; ++j) who.push_back(pos[j].second);
      std::sort(who.begin(), who.end());
      const auto distinct = std::unique(who.begin(), who.end()) - who.begin();
      if (i > start &&
          distinct >= std::min<std::ptrdiff_t>(o.min_spectra_per_band, static_cast<std::ptrdiff_t>(spectra.size())))
        bands.push_back(pos[start + (i - start) / 2].first);
      start = i;
    }
  }
  return bands;
}

struct BandSample {
  double height = 0, snr = 0, rate = 0;
  bool covered = false;  // the band lies inside this spectrum's axis
  bool found = false;    // a detected peak belongs to it
};

// The band's value in one spectrum is the pipeline's nearest detected peak within the
// tolerance: its fitted amplitude separates overlapping bands (1250/1300 cm-1 of the Rb film)
// where the raw maximum would carry the neighbour's tail.
BandSample measure(const SweepSpectrum& s, double band, double tol) {
  BandSample b;
  const auto [lo, hi] = std::minmax(s.shift_cm1.front(), s.shift_cm1.back());
  b.covered = band >= lo - tol && band <= hi + tol;
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < s.peak_shifts_cm1.size(); ++i) {
    const double d = std::abs(s.peak_shifts_cm1[i] - band);
    if (d <= tol && (!best || d < std::abs(s.peak_shifts_cm1[*best] - band))) best = i;
  }
  if (!best) return b;
  b.found = true;
  b.height = s.peak_heights[*best];
  b.snr = s.peak_snr[*best];
  b.rate = b.height / (s.power_mw * s.integration_ms * 1e-3);
  return b;
}

double mean_of(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x;
  return v.empty() ? 0 : m / static_cast<double>(v.size());
}

double sd_of(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = mean_of(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

const ExcitationRow* row_at(const SweepResult& r, double nm) {
  for (const auto& row : r.rows)
    if (std::abs(row.excitation_nm - nm) < 1.0) return &row;
  return nullptr;
}

ClaimCheck check_claim(const SweepResult& r, const std::vector<std::vector<double>>& rate_sem) {
  ClaimCheck c;
  const ExcitationRow* r325 = row_at(r, 325);
  const ExcitationRow* r735 = row_at(r, 735);
  const ExcitationRow* r1100 = row_at(r, 1100);
  if (r325 == nullptr || r735 == nullptr || r1100 == nullptr) {
    c.why_not = "the sweep lacks one of 325, 735 and 1100 nm";
    return c;
  }
  // The band seen at all three with the highest worst-case SNR.
  std::optional<std::size_t> pick;
  double pick_snr = 0;
  for (std::size_t b = 0; b < r.bands_cm1.size(); ++b) {
    const double worst = std::min({r325->bands[b].snr, r735->bands[b].snr, r1100->bands[b].snr});
    if (r325->bands[b].detected && r735->bands[b].detected && r1100->bands[b].detected && worst > pick_snr) {
      pick = b;
      pick_snr = worst;
    }
  }
  if (!pick) {
    c.why_not = "no band is detected at all of 325, 735 and 1100 nm";
    return c;
  }
  const std::size_t b = *pick;
  const auto idx = [&](const ExcitationRow* row) { return static_cast<std::size_t>(row - r.rows.data()); };
  const double v325 = r325->bands[b].rate_counts_per_mw_s, v735 = r735->bands[b].rate_counts_per_mw_s;
  const double v1100 = r1100->bands[b].rate_counts_per_mw_s;
  const auto rel = [&](const ExcitationRow* row, double v) { return rate_sem[idx(row)][b] / v; };
  c.evaluated = true;
  c.band_cm1 = r.bands_cm1[b];
  c.gain_vs_325_percent = 100 * (v1100 / v325 - 1);
  c.gain_vs_735_percent = 100 * (v1100 / v735 - 1);
  const double u1100 = rel(r1100, v1100);
  const double u325 = 100 * (v1100 / v325) * std::hypot(u1100, rel(r325, v325));
  const double u735 = 100 * (v1100 / v735) * std::hypot(u1100, rel(r735, v735));
  c.sigma_vs_325_percent = u325;
  c.sigma_vs_735_percent = u735;
  c.uncertainty_percent = std::max(u325, u735);
  c.verdict_vs_325 = claim_verdict(c.gain_vs_325_percent, u325);
  c.verdict_vs_735 = claim_verdict(c.gain_vs_735_percent, u735);
  if (c.verdict_vs_325 == Verdict::contradicted || c.verdict_vs_735 == Verdict::contradicted)
    c.verdict = Verdict::contradicted;
  else if (c.verdict_vs_325 == Verdict::supported && c.verdict_vs_735 == Verdict::supported)
    c.verdict = Verdict::supported;
  else
    c.verdict = Verdict::inconclusive;
  return c;
}

}  // namespace

std::string_view to_string(Verdict v) {
  switch (v) {
    case Verdict::supported: return "supported";
    case Verdict::contradicted: return "contradicted";
    case Verdict::inconclusive: return "inconclusive";
  }
  return "inconclusive";
}

Verdict claim_verdict(double gain_percent, double sigma_percent) {
  const double lo = gain_percent - 1.96 * sigma_percent, hi = gain_percent + 1.96 * sigma_percent;
  if (!(sigma_percent >= 0) || !std::isfinite(lo) || !std::isfinite(hi)) return Verdict::inconclusive;
  if (lo >= 10 && hi <= 30) return Verdict::supported;
  if (lo > 20 || hi < 20) return Verdict::contradicted;
  return Verdict::inconclusive;
}

Result<std::vector<SweepResult>> analyse_sweep(std::span<const SweepSpectrum> spectra, const SweepOptions& o) {
  if (!(o.band_tolerance_cm1 > 0)) return fail(Errc::invalid_argument, "sweep: band tolerance must be > 0 cm-1");
  std::vector<std::string> samples;
  for (const auto& s : spectra) {
    if (auto ok = check_spectrum(s); !ok) return tl::unexpected(ok.error());
    if (std::find(samples.begin(), samples.end(), s.sample) == samples.end()) samples.push_back(s.sample);
  }
  std::vector<SweepResult> out;
  for (const auto& name : samples) {
    std::vector<const SweepSpectrum*> mine;
    for (const auto& s : spectra)
      if (s.sample == name) mine.push_back(&s);
    SweepResult r;
    r.sample = name;
    for (const auto* s : mine)
      if (!s->simulated_sample.empty() && std::find(r.simulated_samples.begin(), r.simulated_samples.end(),
                                                    s->simulated_sample) == r.simulated_samples.end())
        r.simulated_samples.push_back(s->simulated_sample);
    r.lambda_opt_nm = o.lambda_opt_nm;
    r.lambda_opt_sigma_nm = o.lambda_opt_sigma_nm;
    r.lambda_opt_used_nm = o.lambda_opt_used_nm;
    r.bands_cm1 = o.bands_cm1.empty() ? cluster_bands(mine, o) : o.bands_cm1;

    std::vector<double> excitations;
    for (const auto* s : mine)
      if (std::none_of(excitations.begin(), excitations.end(),
                       [&](double e) { return std::abs(e - s->excitation_nm) < k_same_excitation_nm; }))
        excitations.push_back(s->excitation_nm);
    std::sort(excitations.begin(), excitations.end());

    std::vector<std::vector<double>> rate_sem;  // per row, per band: standard error of the mean rate
    for (double ex : excitations) {
      ExcitationRow row;
      row.excitation_nm = ex;
      std::vector<const SweepSpectrum*> reps;
      for (const auto* s : mine)
        if (std::abs(s->excitation_nm - ex) < k_same_excitation_nm) reps.push_back(s);
      row.repeats = static_cast<int>(reps.size());
      std::vector<double> sems;
      for (double band : r.bands_cm1) {
        std::vector<double> h, snr, rate;
        for (const auto* s : reps) {
          const BandSample m = measure(*s, band, o.band_tolerance_cm1);
          if (!m.covered) continue;
          h.push_back(m.found ? m.height : 0.0);  // not found in a repeat: counts as absent there
          snr.push_back(m.found ? m.snr : 0.0);
          rate.push_back(m.found ? m.rate : 0.0);
        }
        BandAtExcitation b;
        b.shift_cm1 = band;
        b.height_counts = mean_of(h);
        b.height_sd_counts = sd_of(h);
        b.rate_counts_per_mw_s = mean_of(rate);
        b.snr = mean_of(snr);
        b.detected = !h.empty() && b.snr >= o.detect_snr;
        sems.push_back(rate.size() > 1 ? sd_of(rate) / std::sqrt(static_cast<double>(rate.size())) : 0.0);
        if (b.detected) ++row.detected_bands;
        if (b.snr > row.best_snr) {
          row.best_snr = b.snr;
          row.best_band_cm1 = band;
        }
        row.bands.push_back(b);
      }
      rate_sem.push_back(std::move(sems));
      r.rows.push_back(std::move(row));
    }
    double best = -1;
    for (const auto& row : r.rows)
      if (row.best_snr > best) {
        best = row.best_snr;
        r.best_excitation_nm = row.excitation_nm;
      }
    r.claim = check_claim(r, rate_sem);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace ramanbench::core::sweep
