// Savitzky-Golay coefficients from Gram polynomials, and scipy's mode='interp' filter.
#include <cmath>
#include <fmt/format.h>

#include "ramanbench/spectra/smoothing.hpp"
#include "stage_checks.hpp"

namespace ramanbench::spectra {

namespace {

constexpr std::string_view kStage = "savgol";

// Dot coefficients for the `deriv`-th derivative at `pos` (samples from the window start) of
// the least-squares polynomial of degree `order` through `w` equally spaced samples.
//
// The samples are mapped to u in [-1, 1]; the polynomials q_0..q_order orthogonal on those
// points follow q_{j+1} = (u - a_j) q_j - b_j q_{j-1}. With them the fit needs no linear
// solve: value^(m)(u_e) = sum_j q_j^(m)(u_e) <q_j, y> / <q_j, q_j>, so
// c_k = sum_j q_j(u_k) q_j^(m)(u_e) / <q_j, q_j>.
std::vector<double> gram_coeffs(int w, int order, int deriv, double delta, double pos) {
  using LD = long double;
  const auto n = static_cast<std::size_t>(w);
  std::vector<double> out(n, 0.0);
  if (deriv > order) return out;
  const LD half = w > 1 ? static_cast<LD>(w - 1) / 2 : 1.0L;
  std::vector<LD> u(n);
  for (std::size_t k = 0; k < n; ++k) u[k] = (static_cast<LD>(k) - half) / half;
  const LD ue = (static_cast<LD>(pos) - half) / half;
  // Through unsigned, so the compiler sees that m + 1 cannot wrap to 0.
  const std::size_t m = static_cast<unsigned>(deriv);

  std::vector<LD> q_prev(n, 0.0L), q(n, 1.0L), q_next(n);
  // d[r] = r-th derivative of the current q at ue; d_prev likewise for q_{j-1}.
  std::vector<LD> d(m + 1, 0.0L), d_prev(m + 1, 0.0L), d_next(m + 1);
  d.front() = 1.0L;  // size m + 1 >= 1
  std::vector<LD> c(n, 0.0L);
  LD norm_prev = 1.0L;
  for (int j = 0; j <= order; ++j) {
    LD norm = 0, moment = 0;
    for (std::size_t k = 0; k < n; ++k) {
      norm += q[k] * q[k];
      moment += u[k] * q[k] * q[k];
    }
    const LD scale = d[m] / norm;
    for (std::size_t k = 0; k < n; ++k) c[k] += q[k] * scale;
    if (j == order) break;
    const LD a = moment / norm;
    const LD b = j == 0 ? 0.0L : norm / norm_prev;
    for (std::size_t k = 0; k < n; ++k) q_next[k] = (u[k] - a) * q[k] - b * q_prev[k];
    for (std::size_t r = 0; r <= m; ++r)
      d_next[r] = (ue - a) * d[r] - b * d_prev[r] + (r > 0 ? static_cast<LD>(r) * d[r - 1] : 0.0L);
    q_prev.swap(q);
    q.swap(q_next);
    d_prev.swap(d);
    d.swap(d_next);
    norm_prev = norm;
  }
  // d/dt = (1/half) d/du, and the physical spacing is delta.
  const LD factor = std::pow(1.0L / (half * static_cast<LD>(delta)), static_cast<LD>(deriv));
  for (std::size_t k = 0; k < n; ++k) out[k] = static_cast<double>(c[k] * factor);
  return out;
}

Result<void> check_params(int window_length, int polyorder, const SavgolOptions& options) {
  if (window_length < 1)
    return detail::bad_parameter(kStage, "window_length", fmt::format("must be positive, got {}", window_length));
  if (polyorder < 0)
    return detail::bad_parameter(kStage, "polyorder", fmt::format("must be non-negative, got {}", polyorder));
  if (polyorder >= window_length)
    return detail::bad_parameter(kStage, "polyorder",
                                 fmt::format("({}) must be less than window_length ({})", polyorder, window_length));
  if (options.deriv < 0)
    return detail::bad_parameter(kStage, "deriv", fmt::format("must be non-negative, got {}", options.deriv));
  if (!(options.delta > 0) || !std::isfinite(options.delta))
    return detail::bad_parameter(kStage, "delta", fmt::format("must be a positive number, got {}", options.delta));
  return {};
}

double dot(const std::vector<double>& c, std::span<const double> y, std::size_t start) {
  double acc = 0;
  for (std::size_t k = 0; k < c.size(); ++k) acc += c[k] * y[start + k];
  return acc;
}

}  // namespace

Result<std::vector<double>> savgol_coeffs(int window_length, int polyorder, const SavgolOptions& options, double pos) {
  if (auto r = check_params(window_length, polyorder, options); !r) return tl::unexpected(r.error());
  if (pos < 0) pos = static_cast<double>(window_length - 1) / 2;
  if (!(pos < window_length) || !std::isfinite(pos))
    return detail::bad_parameter(kStage, "pos", fmt::format("must be in [0, window_length), got {}", pos));
  return gram_coeffs(window_length, polyorder, options.deriv, options.delta, pos);
}

Result<std::vector<double>> savgol_filter(std::span<const double> y, int window_length, int polyorder,
                                          const SavgolOptions& options) {
  if (auto r = check_params(window_length, polyorder, options); !r) return tl::unexpected(r.error());
  if (auto r = detail::check_min_size(kStage, "y", y.size(), 1); !r) return tl::unexpected(r.error());
  // scipy 1.9+ accepts an even window but evaluates its interior half a sample to the right
  // of its edges (scipy gh-24512; the fix proposed upstream rejects it): refuse it here.
  if (window_length % 2 == 0)
    return detail::bad_parameter(
        kStage, "window_length",
        fmt::format("must be odd, got {} (an even window shifts the output half a sample)", window_length));
  if (static_cast<std::size_t>(window_length) > y.size())
    return detail::bad_parameter(kStage, "window_length",
                                 fmt::format("({}) is longer than the spectrum ({} points)", window_length, y.size()));
  if (auto r = detail::check_finite(kStage, "y", y); !r) return tl::unexpected(r.error());

  const auto n = y.size();
  const auto w = static_cast<std::size_t>(window_length);
  const std::size_t h = w / 2;
  std::vector<double> out(n);
  // Interior: the window centred on i.
  const std::vector<double> interior =
      gram_coeffs(window_length, polyorder, options.deriv, options.delta, static_cast<double>(h));
  for (std::size_t i = h; i + h < n; ++i) out[i] = dot(interior, y, i - h);
  // Edges: the polynomial through the first / last w samples, evaluated at each edge sample.
  for (std::size_t i = 0; i < h; ++i) {
    const auto left = gram_coeffs(window_length, polyorder, options.deriv, options.delta, static_cast<double>(i));
    out[i] = dot(left, y, 0);
    const std::size_t j = n - h + i;  // right-edge output index
    const auto right =
        gram_coeffs(window_length, polyorder, options.deriv, options.delta, static_cast<double>(j - (n - w)));
    out[j] = dot(right, y, n - w);
  }
  return out;
}

}  // namespace ramanbench::spectra
