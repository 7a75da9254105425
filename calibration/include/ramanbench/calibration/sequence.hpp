// Raman pulse sequences of the interferometer: Mach-Zehnder (pi/2-pi-pi/2, pulses at 0, T, 2T)
// and butterfly (pi/2-pi-pi-pi/2, pulses at 0, T/2, 3T/2, 2T). Their pulse weights w_i (the
// interferometer phase is sum_i w_i phi_i), their area multiples (in pi/2 pulses) and the
// moment sums sum_i w_i t_i^n (docs/calibration.md, "Pulse sequences and moment sums").
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace ramanbench::calibration {

enum class Geometry { mach_zehnder, butterfly };

std::string_view to_string(Geometry g);
std::optional<Geometry> parse_geometry(std::string_view text);  // "mach-zehnder" | "butterfly"

inline constexpr std::size_t k_max_pulses = 4;

struct PulseSequence {
  Geometry geometry = Geometry::mach_zehnder;
  std::size_t count = 0;
  std::array<double, k_max_pulses> time_over_T{};  // pulse start times in units of T
  std::array<double, k_max_pulses> weight{};       // w_i
  std::array<double, k_max_pulses> area_pi2{};     // pulse length in pi/2-pulse lengths (1 or 2)

  // sum_i w_i (t_i)^n with t_i = time_over_T[i] * T_s.
  [[nodiscard]] double moment(int n, double T_s) const;
  // Light exposure of one atom, in pi/2-pulse lengths (4 for MZ, 6 for butterfly).
  [[nodiscard]] double total_area_pi2() const;
  // Duration of the sequence, first pulse to last (2T for both).
  [[nodiscard]] double duration_s(double T_s) const { return time_over_T[count - 1] * T_s; }
};

PulseSequence make_sequence(Geometry g);

}  // namespace ramanbench::calibration
