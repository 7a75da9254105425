// Helpers for the processing-stage tests: read the shared real spectra (two-column .xy and
// the BWTek export with its Dark/Raw columns) without depending on the file-format readers,
// which live in another part of the library.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "ramanbench/test_support.hpp"

namespace ramanbench::test {

inline std::optional<std::filesystem::path> shared_xy(const std::string& stem) {
  const auto dir = shared_dir();
  if (!dir) return std::nullopt;
  auto p = *dir / "data" / "raman" / "xy" / (stem + ".xy");
  if (!std::filesystem::exists(p)) return std::nullopt;
  return p;
}

inline std::optional<Xy> load_shared_xy(const std::string& stem) {
  const auto p = shared_xy(stem);
  return p ? read_xy(*p) : std::nullopt;
}

// Linear resampling of y onto n equally spaced sample positions.
inline std::vector<double> resample(const std::vector<double>& y, std::size_t n) {
  std::vector<double> out(n);
  const double scale = static_cast<double>(y.size() - 1) / static_cast<double>(n - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * scale;
    const auto k = std::min(static_cast<std::size_t>(t), y.size() - 2);
    const double f = t - static_cast<double>(k);
    out[i] = y[k] + f * (y[k + 1] - y[k]);
  }
  return out;
}

inline double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double e : v) m = std::max(m, std::abs(e));
  return m;
}

}  // namespace ramanbench::test
