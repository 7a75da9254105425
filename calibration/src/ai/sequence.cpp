// Pulse sequences and their moment sums (docs/calibration.md, "Pulse sequences and moment sums").
#include "ramanbench/calibration/sequence.hpp"

#include <cmath>

namespace ramanbench::calibration {

std::string_view to_string(Geometry g) { return g == Geometry::butterfly ? "butterfly" : "mach-zehnder"; }

std::optional<Geometry> parse_geometry(std::string_view text) {
  if (text == "mach-zehnder") return Geometry::mach_zehnder;
  if (text == "butterfly") return Geometry::butterfly;
  return std::nullopt;
}

PulseSequence make_sequence(Geometry g) {
  PulseSequence s;
  s.geometry = g;
  if (g == Geometry::mach_zehnder) {
    s.count = 3;
    s.time_over_T = {0.0, 1.0, 2.0, 0.0};
    s.weight = {1.0, -2.0, 1.0, 0.0};
    s.area_pi2 = {1.0, 2.0, 1.0, 0.0};
  } else {
    s.count = 4;
    s.time_over_T = {0.0, 0.5, 1.5, 2.0};
    s.weight = {1.0, -2.0, 2.0, -1.0};
    s.area_pi2 = {1.0, 2.0, 2.0, 1.0};
  }
  return s;
}

double PulseSequence::moment(int n, double T_s) const {
  double sum = 0.0;
  for (std::size_t i = 0; i < count; ++i) sum += weight[i] * std::pow(time_over_T[i] * T_s, n);
  return sum;
}

double PulseSequence::total_area_pi2() const {
  double sum = 0.0;
  for (std::size_t i = 0; i < count; ++i) sum += area_pi2[i];
  return sum;
}

}  // namespace ramanbench::calibration
