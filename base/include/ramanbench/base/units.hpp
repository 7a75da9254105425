// Time as the project passes it (docs/architecture.md, "Units and time"): std::chrono
// durations between modules and at the devices; a double only where a person types or reads a
// number (a GUI field, a plan's integration_ms, a file's metadata), with its unit in the name.
// These are the conversions between the two, in one place.
#pragma once

#include <chrono>
#include <cmath>

namespace ramanbench::base {

using Milliseconds = std::chrono::duration<double, std::milli>;  // fractional ms, as shown and typed

// A duration as fractional milliseconds, for display, files and logs.
template <class Rep, class Period>
double to_ms(std::chrono::duration<Rep, Period> d) {
  return Milliseconds(d).count();
}

// Milliseconds as typed, to whole microseconds rounded to nearest: what a spectrometer is set to.
inline std::chrono::microseconds microseconds_from_ms(double ms) {
  return std::chrono::microseconds(static_cast<long long>(std::llround(ms * 1000)));
}

}  // namespace ramanbench::base
