// Blend merging, offset search and nearest one-to-one matching of peaks to references.
#include "xaxis_match.hpp"

#include "xaxis_peaks.hpp"
#include "ramanbench/base/statistics.hpp"

#include <algorithm>
#include <cmath>

namespace ramanbench::spectra::xcal_detail {

double robust_sigma(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = median(v);
  std::vector<double> dev;
  dev.reserve(v.size());
  for (const double x : v) dev.push_back(std::fabs(x - m));
  return 1.4826 * median(dev);
}

std::vector<Reference> profile_references(std::span<const EmissionLine> unsorted, double fwhm, double blend_shift) {
  std::vector<Reference> out;
  if (unsorted.empty() || !(fwhm > 0)) return out;
  // Callers may concatenate lists (a neon-argon lamp); the grid below needs them in order.
  std::vector<EmissionLine> lines(unsorted.begin(), unsorted.end());
  std::sort(lines.begin(), lines.end(),
            [](const EmissionLine& a, const EmissionLine& b) { return a.wavelength_nm_air < b.wavelength_nm_air; });
  const double sigma = fwhm / (2 * std::sqrt(2 * std::log(2.0)));
  const double step = fwhm / 24;  // fine enough that sampling adds < 1e-3 FWHM to the centres
  const double lo = lines.front().wavelength_nm_air - 5 * fwhm;
  const double hi = lines.back().wavelength_nm_air + 5 * fwhm;
  const auto n = static_cast<std::size_t>((hi - lo) / step) + 1;
  std::vector<double> x(n), y(n, 0.0);
  double strongest = 0;
  for (const auto& l : lines) strongest = std::max(strongest, l.relative_intensity);
  for (std::size_t i = 0; i < n; ++i) x[i] = lo + static_cast<double>(i) * step;
  for (const auto& l : lines) {
    const auto first = static_cast<std::size_t>(std::max(0.0, (l.wavelength_nm_air - 6 * fwhm - lo) / step));
    for (std::size_t i = first; i < n && x[i] <= l.wavelength_nm_air + 6 * fwhm; ++i) {
      const double z = (x[i] - l.wavelength_nm_air) / sigma;
      y[i] += l.relative_intensity * std::exp(-0.5 * z * z);
    }
  }
  PeakLocatorOptions po;
  po.min_snr = 0;  // noise-free: keep every maximum, the prominence cut below decides
  for (const auto& p : locate_peaks(x, y, po)) {
    if (!(p.prominence > 1e-4 * strongest)) continue;
    Reference r;
    r.position = p.position;
    r.intensity = p.height;
    // The line contributing most at the peak is the one the peak "belongs" to.
    double best = -1, lead = p.position;
    for (const auto& l : lines) {
      const double z = (p.position - l.wavelength_nm_air) / sigma;
      const double c = l.relative_intensity * std::exp(-0.5 * z * z);
      if (c > best) {
        best = c;
        lead = l.wavelength_nm_air;
      }
    }
    r.blended = std::fabs(p.position - lead) > blend_shift * fwhm;
    out.push_back(r);
  }
  return out;
}

double best_offset(std::span<const double> predicted, std::span<const double> weights, std::span<const Reference> refs,
                   double max_offset, double sigma) {
  if (refs.empty() || !(sigma > 0) || !(max_offset > 0)) return 0;
  double imax = 0;
  for (const auto& r : refs) imax = std::max(imax, r.intensity);
  std::vector<double> rw;
  for (const auto& r : refs) rw.push_back(imax > 0 ? std::log1p(10 * r.intensity / imax) : 1.0);
  const double step = sigma / 4;
  const auto steps = static_cast<long>(std::ceil(max_offset / step));
  double best = 0, best_score = -1;
  for (long s = -steps; s <= steps; ++s) {
    const double d = static_cast<double>(s) * step;
    double score = 0;
    for (std::size_t p = 0; p < predicted.size(); ++p) {
      const double x = predicted[p] + d;
      // Only references within a few sigma can contribute; find them by binary search.
      auto it = std::lower_bound(refs.begin(), refs.end(), x - 4 * sigma,
                                 [](const Reference& r, double v) { return r.position < v; });
      double m = 0;
      for (; it != refs.end() && it->position <= x + 4 * sigma; ++it) {
        const double z = (x - it->position) / sigma;
        m = std::max(m, std::exp(-0.5 * z * z) * rw[static_cast<std::size_t>(it - refs.begin())]);
      }
      score += (weights.empty() ? 1.0 : weights[p]) * m;
    }
    // A tiny preference for small offsets breaks ties on periodic-looking line patterns.
    score -= 1e-9 * std::fabs(d);
    if (score > best_score) {
      best_score = score;
      best = d;
    }
  }
  return best;
}

std::vector<int> match_nearest(std::span<const double> predicted, std::span<const Reference> refs, double tol) {
  std::vector<int> match(predicted.size(), -1);
  std::vector<double> dist(predicted.size(), 0);
  std::vector<int> owner(refs.size(), -1);
  for (std::size_t p = 0; p < predicted.size(); ++p) {
    auto it = std::lower_bound(refs.begin(), refs.end(), predicted[p],
                               [](const Reference& r, double v) { return r.position < v; });
    int best = -1;
    double bd = tol;
    for (auto c : {it, it == refs.begin() ? refs.end() : it - 1}) {
      if (c == refs.end()) continue;
      const double d = std::fabs(c->position - predicted[p]);
      if (d <= bd) {
        bd = d;
        best = static_cast<int>(c - refs.begin());
      }
    }
    if (best < 0) continue;
    const auto b = static_cast<std::size_t>(best);
    if (owner[b] >= 0) {
      const auto q = static_cast<std::size_t>(owner[b]);
      if (dist[q] <= bd) continue;
      match[q] = -1;
    }
    owner[b] = static_cast<int>(p);
    match[p] = best;
    dist[p] = bd;
  }
  return match;
}

}  // namespace ramanbench::spectra::xcal_detail
