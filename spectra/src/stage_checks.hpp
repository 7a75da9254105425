// Input checks shared by the processing stages, so every stage rejects bad input the same
// way: Errc::invalid_argument with a message that names the stage, the parameter or array,
// and the offending index or value.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>

#include "ramanbench/base/error.hpp"

namespace ramanbench::spectra::detail {

// "stage: array[i] is not finite (nan)" for the first NaN/inf.
Result<void> check_finite(std::string_view stage, std::string_view array, std::span<const double> values);

// At least `min_points` points in `array`.
Result<void> check_min_size(std::string_view stage, std::string_view array, std::size_t size, std::size_t min_points);

// Same number of points in two arrays; the message names both lengths.
Result<void> check_same_size(std::string_view stage, std::string_view a, std::size_t size_a, std::string_view b,
                             std::size_t size_b);

// Strictly increasing or strictly decreasing x, checked after check_finite.
Result<void> check_monotonic(std::string_view stage, std::string_view array, std::span<const double> x);

tl::unexpected<Error> bad_parameter(std::string_view stage, std::string_view parameter, std::string_view why);

}  // namespace ramanbench::spectra::detail
