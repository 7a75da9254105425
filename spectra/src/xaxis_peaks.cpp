// Private peak locator: local maxima, topographic prominence, local linear baseline and a
// Gaussian (log-parabola) centre fit over the upper part of each peak.
#include "xaxis_peaks.hpp"
#include "ramanbench/base/statistics.hpp"

#include <algorithm>
#include <cmath>

namespace ramanbench::spectra::xcal_detail {
namespace {

using base::median;

// Local maxima (the middle sample of a flat top), as scipy's find_peaks defines them.
std::vector<std::size_t> local_maxima(std::span<const double> y) {
  std::vector<std::size_t> out;
  const std::size_t n = y.size();
  std::size_t i = 1;
  while (i + 1 < n) {
    if (y[i - 1] < y[i]) {
      std::size_t ahead = i + 1;
      while (ahead + 1 < n && y[ahead] == y[i]) ++ahead;
      if (y[ahead] < y[i]) {
        out.push_back((i + ahead - 1) / 2);
        i = ahead;
      }
    }
    ++i;
  }
  return out;
}

struct Bases {
  std::size_t left = 0;
  std::size_t right = 0;
  double prominence = 0;
};

Bases prominence_of(std::span<const double> y, std::size_t peak, std::size_t window) {
  const std::size_t n = y.size();
  const std::size_t lo = window == 0 || peak < window ? 0 : peak - window;
  const std::size_t hi = window == 0 ? n - 1 : std::min(n - 1, peak + window);
  Bases b;
  b.left = peak;
  double left_min = y[peak];
  for (std::size_t j = peak; j-- > lo;) {
    if (y[j] > y[peak]) break;
    if (y[j] < left_min) {
      left_min = y[j];
      b.left = j;
    }
  }
  b.right = peak;
  double right_min = y[peak];
  for (std::size_t j = peak + 1; j <= hi; ++j) {
    if (y[j] > y[peak]) break;
    if (y[j] < right_min) {
      right_min = y[j];
      b.right = j;
    }
  }
  b.prominence = y[peak] - std::max(left_min, right_min);
  return b;
}

// Solves the 3x3 weighted normal equations for z ~ c0 + c1 s + c2 s^2 (s small integers).
bool fit_parabola(const std::vector<double>& s, const std::vector<double>& z, const std::vector<double>& w,
                  double c[3]) {
  double m[3][4] = {};
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double p[3] = {1, s[k], s[k] * s[k]};
    for (int r = 0; r < 3; ++r) {
      for (int col = 0; col < 3; ++col) m[r][col] += w[k] * p[r] * p[col];
      m[r][3] += w[k] * p[r] * z[k];
    }
  }
  for (int col = 0; col < 3; ++col) {  // Gauss-Jordan with partial pivoting
    int piv = col;
    for (int r = col + 1; r < 3; ++r)
      if (std::fabs(m[r][col]) > std::fabs(m[piv][col])) piv = r;
    if (!(std::fabs(m[piv][col]) > 1e-300)) return false;
    for (int k = 0; k < 4; ++k) std::swap(m[col][k], m[piv][k]);
    for (int r = 0; r < 3; ++r) {
      if (r == col) continue;
      const double f = m[r][col] / m[col][col];
      for (int k = col; k < 4; ++k) m[r][k] -= f * m[col][k];
    }
  }
  for (int r = 0; r < 3; ++r) c[r] = m[r][3] / m[r][r];
  return std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]);
}

// Centre (offset from the peak sample) and FWHM (samples) of one peak above a linear baseline.
void refine(std::span<const double> y, std::size_t i, const Bases& b, double fit_fraction, LocatedPeak& out) {
  const std::size_t n = y.size();
  const double half_level = y[i] - 0.5 * b.prominence;
  std::size_t l = i, r = i;
  while (l > b.left && y[l - 1] > half_level) --l;
  while (r < b.right && y[r + 1] > half_level) ++r;
  const double hw = std::max(1.0, 0.5 * static_cast<double>(r - l + 1));

  // Local baseline through the lowest sample on each side within a few half-widths: far
  // enough to clear the peak's own wings, near enough to follow a sloping background.
  const auto reach = static_cast<std::size_t>(std::ceil(4 * hw)) + 2;
  const std::size_t wl = std::max(b.left, i > reach ? i - reach : 0);
  const std::size_t wr = std::min(b.right, std::min(n - 1, i + reach));
  std::size_t bl = i, br = i;
  for (std::size_t j = wl; j < i; ++j)
    if (y[j] < y[bl]) bl = j;
  for (std::size_t j = i + 1; j <= wr; ++j)
    if (y[j] < y[br]) br = j;
  const auto base = [&](std::size_t k) {
    if (br == bl) return y[bl];
    const double t = (static_cast<double>(k) - static_cast<double>(bl)) / static_cast<double>(br - bl);
    return y[bl] + t * (y[br] - y[bl]);
  };
  out.height = y[i] - base(i);

  std::vector<double> s, z, w;
  if (out.height > 0) {
    std::size_t fl = i, fr = i;
    while (fl > bl && y[fl - 1] - base(fl - 1) > fit_fraction * out.height) --fl;
    while (fr < br && y[fr + 1] - base(fr + 1) > fit_fraction * out.height) ++fr;
    if (fr - fl < 2) {  // too narrow for three points above half height: use the neighbours
      fl = i > 0 ? i - 1 : i;
      fr = std::min(n - 1, i + 1);
    }
    for (std::size_t k = fl; k <= fr; ++k) {
      const double h = y[k] - base(k);
      if (!(h > 0)) {
        s.clear();
        break;
      }
      s.push_back(static_cast<double>(k) - static_cast<double>(i));
      z.push_back(std::log(h));
      w.push_back(h * h);  // Caruana weighting: log-space noise scales as 1/h
    }
  }
  double c[3];
  if (s.size() >= 3 && fit_parabola(s, z, w, c) && c[2] < 0) {
    const double off = -c[1] / (2 * c[2]);
    if (off >= s.front() - 0.5 && off <= s.back() + 0.5) {
      out.index = static_cast<double>(i) + off;
      out.fwhm = 2.0 * std::sqrt(std::log(2.0) / -c[2]);  // of the Gaussian fitted to the top
      return;
    }
  }
  // Fallback: plain three-point parabola on the samples.
  const double ym = i > 0 ? y[i - 1] : y[i], yp = i + 1 < n ? y[i + 1] : y[i];
  const double den = ym - 2 * y[i] + yp;
  const double off = den < 0 ? 0.5 * (ym - yp) / den : 0.0;
  out.index = static_cast<double>(i) + std::clamp(off, -0.5, 0.5);
  out.fwhm = 2 * hw;
}

}  // namespace

double estimate_noise(std::span<const double> y) {
  // Second differences cancel a locally linear signal; for white noise their sigma is sqrt(6) sigma.
  if (y.size() < 3) return 1e-300;
  std::vector<double> d(y.size() - 2);
  double peak = 0;
  for (std::size_t i = 1; i + 1 < y.size(); ++i) {
    d[i - 1] = y[i + 1] - 2 * y[i] + y[i - 1];
    peak = std::max(peak, std::fabs(y[i]));
  }
  const double med = median(d);
  for (auto& v : d) v = std::fabs(v - med);
  const double sigma = median(d) / (0.6745 * std::sqrt(6.0));
  return std::max(sigma, std::max(peak, 1.0) * 1e-9);
}

double interpolate_at(std::span<const double> x, double index) {
  if (x.empty()) return 0;
  if (index <= 0) return x.front();
  const double last = static_cast<double>(x.size() - 1);
  if (index >= last) return x.back();
  const auto k = static_cast<std::size_t>(std::floor(index));
  const double t = index - static_cast<double>(k);
  return x[k] + t * (x[k + 1] - x[k]);
}

std::vector<LocatedPeak> locate_peaks(std::span<const double> x, std::span<const double> y,
                                      const PeakLocatorOptions& options) {
  std::vector<LocatedPeak> out;
  if (y.size() < 3 || x.size() != y.size()) return out;
  const double noise = estimate_noise(y);
  for (const std::size_t i : local_maxima(y)) {
    const Bases b = prominence_of(y, i, options.prominence_window);
    const double snr = b.prominence / noise;
    if (!(snr >= options.min_snr)) continue;
    LocatedPeak p;
    p.prominence = b.prominence;
    p.snr = snr;
    refine(y, i, b, options.fit_fraction, p);
    p.position = interpolate_at(x, p.index);
    // FWHM from samples to x units with the local spacing.
    const std::size_t k = std::min(i, x.size() - 2);
    p.fwhm *= std::fabs(x[k + 1] - x[k]);
    out.push_back(p);
  }
  return out;
}

}  // namespace ramanbench::spectra::xcal_detail
