// Nonlinearity correction: counts / poly(counts), SeaBreeze convention.
#include "ramanbench/spectra/nonlinearity.hpp"

#include <cmath>
#include <fmt/format.h>

#include "ramanbench/spectra/spectrum.hpp"
#include "stage_checks.hpp"

namespace ramanbench::spectra {

namespace {
constexpr std::string_view kStage = "nonlinearity";
}

Result<std::vector<double>> correct_nonlinearity(std::span<const double> dark_corrected_counts,
                                                 const NonlinearityParams& params) {
  if (auto r = detail::check_min_size(kStage, "counts", dark_corrected_counts.size(), 1); !r)
    return tl::unexpected(r.error());
  if (auto r = detail::check_finite(kStage, "counts", dark_corrected_counts); !r) return tl::unexpected(r.error());
  if (params.coeffs.empty()) return detail::bad_parameter(kStage, "coeffs", "is empty");
  if (auto r = detail::check_finite(kStage, "coeffs", params.coeffs); !r) return tl::unexpected(r.error());
  if (!std::isfinite(params.dark_offset_counts))
    return detail::bad_parameter(kStage, "dark_offset_counts", "is not finite");

  std::vector<double> out(dark_corrected_counts.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double c = dark_corrected_counts[i];
    const double factor = evaluate_polynomial(params.coeffs, c);
    if (!(factor > 0) || !std::isfinite(factor))
      return fail(Errc::numerical,
                  fmt::format("{}: correction polynomial is {} at pixel {} ({} counts); it must be positive", kStage,
                              factor, i, c));
    out[i] = c / factor + params.dark_offset_counts;
  }
  return out;
}

}  // namespace ramanbench::spectra
