// Input checks shared by the processing stages (see stage_checks.hpp).
#include "stage_checks.hpp"

#include <cmath>
#include <fmt/format.h>

namespace ramanbench::spectra::detail {

Result<void> check_finite(std::string_view stage, std::string_view array, std::span<const double> values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]))
      return fail(Errc::invalid_argument, fmt::format("{}: {}[{}] is not finite ({})", stage, array, i, values[i]));
  }
  return {};
}

Result<void> check_min_size(std::string_view stage, std::string_view array, std::size_t size, std::size_t min_points) {
  if (size < min_points)
    return fail(Errc::invalid_argument,
                fmt::format("{}: {} has {} points, needs at least {}", stage, array, size, min_points));
  return {};
}

Result<void> check_same_size(std::string_view stage, std::string_view a, std::size_t size_a, std::string_view b,
                             std::size_t size_b) {
  if (size_a != size_b)
    return fail(Errc::invalid_argument, fmt::format("{}: {} has {} points but {} has {}", stage, a, size_a, b, size_b));
  return {};
}

Result<void> check_monotonic(std::string_view stage, std::string_view array, std::span<const double> x) {
  if (x.size() < 2) return {};
  const bool ascending = x[1] > x[0];
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (ascending ? !(x[i] > x[i - 1]) : !(x[i] < x[i - 1]))
      return fail(Errc::invalid_argument, fmt::format("{}: {} is not strictly monotonic at index {} ({} after {})",
                                                      stage, array, i, x[i], x[i - 1]));
  }
  return {};
}

tl::unexpected<Error> bad_parameter(std::string_view stage, std::string_view parameter, std::string_view why) {
  return fail(Errc::invalid_argument, fmt::format("{}: parameter {} {}", stage, parameter, why));
}

}  // namespace ramanbench::spectra::detail
