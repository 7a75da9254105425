// The real spectrum the benchmarks run on (CHARISMA polystyrene, 10257 points, shipped in
// tests/data) and its linear resampling to N points.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "ramanbench/spectra/formats.hpp"
#include "ramanbench/test_support.hpp"

namespace ramanbench::bench {

inline const std::optional<spectra::Spectrum>& real_spectrum() {
  static const std::optional<spectra::Spectrum> s = []() -> std::optional<spectra::Spectrum> {
    auto r =
        spectra::read_spectrum(test::test_data_dir() / "raman/ramanchada2/FMNT-M_Ho785__PST10_iR785_OP03_8000msx2.txt");
    if (!r) return std::nullopt;
    return std::move(*r);
  }();
  return s;
}

// The spectrum on n evenly spaced x values spanning its axis.
inline spectra::Spectrum resampled(const spectra::Spectrum& d, std::size_t n) {
  spectra::Spectrum out = d;
  out.x.resize(n);
  out.y.resize(n);
  const double x0 = d.x.front(), x1 = d.x.back();
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = x0 + (x1 - x0) * static_cast<double>(i) / static_cast<double>(n - 1);
    while (k + 2 < d.x.size() && d.x[k + 1] < x) ++k;
    const double t = (x - d.x[k]) / (d.x[k + 1] - d.x[k]);
    out.x[i] = x;
    out.y[i] = d.y[k] + t * (d.y[k + 1] - d.y[k]);
  }
  return out;
}

}  // namespace ramanbench::bench
