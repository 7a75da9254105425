// Normalisation by maximum, area, L2 norm, min-max, SNV or a reference band.
#include "ramanbench/spectra/normalize.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "stage_checks.hpp"

namespace ramanbench::spectra {

namespace {

constexpr std::string_view kStage = "normalize";

std::vector<double> scaled(std::span<const double> y, double offset, double divisor) {
  std::vector<double> out(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) out[i] = (y[i] - offset) / divisor;
  return out;
}

tl::unexpected<Error> no_scale(std::string_view method, std::string_view what, double value) {
  return fail(Errc::invalid_argument, fmt::format("{}: method {} needs {} > 0, got {}", kStage, method, what, value));
}

}  // namespace

Result<std::vector<double>> normalize(std::span<const double> x, std::span<const double> y,
                                      const NormalizeParams& params) {
  if (auto r = detail::check_min_size(kStage, "y", y.size(), 1); !r) return tl::unexpected(r.error());
  if (auto r = detail::check_finite(kStage, "y", y); !r) return tl::unexpected(r.error());
  const bool needs_x = params.method == NormalizeMethod::area || params.method == NormalizeMethod::band;
  if (needs_x || !x.empty()) {
    if (auto r = detail::check_same_size(kStage, "x", x.size(), "y", y.size()); !r) return tl::unexpected(r.error());
    if (auto r = detail::check_finite(kStage, "x", x); !r) return tl::unexpected(r.error());
    if (auto r = detail::check_monotonic(kStage, "x", x); !r) return tl::unexpected(r.error());
  }
  const auto [min_it, max_it] = std::minmax_element(y.begin(), y.end());
  switch (params.method) {
    case NormalizeMethod::max:
      if (!(*max_it > 0)) return no_scale("max", "max(y)", *max_it);
      return scaled(y, 0, *max_it);
    case NormalizeMethod::min_max:
      if (!(*max_it > *min_it)) return no_scale("min_max", "max(y) - min(y)", *max_it - *min_it);
      return scaled(y, *min_it, *max_it - *min_it);
    case NormalizeMethod::vector: {
      long double ss = 0;
      for (double v : y) ss += static_cast<long double>(v) * static_cast<long double>(v);
      const auto norm = static_cast<double>(std::sqrt(ss));
      if (!(norm > 0)) return no_scale("vector", "||y||", norm);
      return scaled(y, 0, norm);
    }
    case NormalizeMethod::snv: {
      if (auto r = detail::check_min_size(kStage, "y", y.size(), 2); !r) return tl::unexpected(r.error());
      long double sum = 0;
      for (double v : y) sum += static_cast<long double>(v);
      const auto mean = static_cast<double>(sum / static_cast<long double>(y.size()));
      long double ss = 0;
      for (double v : y) {
        const long double dv = static_cast<long double>(v) - static_cast<long double>(mean);
        ss += dv * dv;
      }
      const auto sd = static_cast<double>(std::sqrt(ss / static_cast<long double>(y.size() - 1)));
      if (!(sd > 0)) return no_scale("snv", "std(y)", sd);
      return scaled(y, mean, sd);
    }
    case NormalizeMethod::area: {
      if (auto r = detail::check_min_size(kStage, "y", y.size(), 2); !r) return tl::unexpected(r.error());
      long double area = 0;
      for (std::size_t i = 1; i < y.size(); ++i)
        area += 0.5L * (static_cast<long double>(y[i]) + static_cast<long double>(y[i - 1])) *
                (static_cast<long double>(x[i]) - static_cast<long double>(x[i - 1]));
      // A descending axis integrates to the negative of the same spectrum on an ascending one.
      if (x.size() > 1 && x[1] < x[0]) area = -area;
      if (!(area > 0)) return no_scale("area", "the integral of y", static_cast<double>(area));
      return scaled(y, 0, static_cast<double>(area));
    }
    case NormalizeMethod::band: {
      if (!std::isfinite(params.band_x)) return detail::bad_parameter(kStage, "band_x", "is not finite");
      const bool ascending = x.size() < 2 || x[1] > x[0];
      const double lo = ascending ? x.front() : x.back();
      const double hi = ascending ? x.back() : x.front();
      if (params.band_x < lo || params.band_x > hi)
        return detail::bad_parameter(kStage, "band_x",
                                     fmt::format("({}) is outside the x range [{}, {}]", params.band_x, lo, hi));
      double value = y.front();
      for (std::size_t i = 1; i < x.size(); ++i) {
        const double a = x[i - 1], b = x[i];
        if ((params.band_x - a) * (params.band_x - b) <= 0) {
          const double t = (params.band_x - a) / (b - a);
          value = y[i - 1] + t * (y[i] - y[i - 1]);
          break;
        }
      }
      if (!(value > 0)) return no_scale("band", fmt::format("y at x = {}", params.band_x), value);
      return scaled(y, 0, value);
    }
  }
  return detail::bad_parameter(kStage, "method", "is not a known normalisation method");
}

}  // namespace ramanbench::spectra
