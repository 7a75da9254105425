// Path enumeration for the fringe of imperfect Raman pulses (docs/calibration.md, "Finite pulses and the path sum").
#include "ramanbench/calibration/fringe.hpp"

#include <cmath>

namespace ramanbench::calibration {

PathStructure make_path_structure(const PulseSequence& seq) {
  PathStructure ps;
  ps.pulses = seq.count;
  struct Info {
    double place = 0;                       // final position in units of hbar k T / m
    std::array<int, k_max_pulses> phase{};  // laser-phase coefficient per pulse
  };
  std::array<Info, 8> info{};
  const unsigned n = static_cast<unsigned>(seq.count);
  for (unsigned mask = 0; mask < (1u << n); ++mask) {
    PathStructure::Path path;
    Info inf;
    bool upper = false;
    for (unsigned i = 0; i < n; ++i) {
      const bool flip = ((mask >> i) & 1u) != 0;
      path.flip[i] = flip;
      // A kick up imprints -phi_i, a kick down +phi_i (the sign convention of b and conj(b)).
      if (flip) inf.phase[i] = upper ? +1 : -1;
      if (flip) upper = !upper;
      // The upper state carries one two-photon recoil, so it moves between pulses.
      if (upper && i + 1 < n) inf.place += seq.time_over_T[i + 1] - seq.time_over_T[i];
    }
    if (!upper) continue;  // detected in |2> only
    info[ps.path_count] = inf;
    ps.paths[ps.path_count++] = path;
  }
  for (std::size_t p = 0; p < ps.path_count; ++p) {
    for (std::size_t q = p + 1; q < ps.path_count; ++q) {
      if (std::abs(info[p].place - info[q].place) > 1e-9) continue;  // do not close: incoherent
      int diff_dot_w = 0;
      bool same = true, plus_w = true, minus_w = true;
      for (std::size_t i = 0; i < seq.count; ++i) {
        const int diff = info[p].phase[i] - info[q].phase[i];
        const int w = static_cast<int>(seq.weight[i]);
        same = same && diff == 0;
        plus_w = plus_w && diff == w;
        minus_w = minus_w && diff == -w;
        diff_dot_w += diff * w;
      }
      (void)diff_dot_w;
      if (same) {
        ps.constant_pairs[ps.constant_count++] = {p, q};
      } else if (plus_w) {
        ps.fringe_pairs[ps.fringe_count++] = {p, q};
      } else if (minus_w) {
        ps.fringe_pairs[ps.fringe_count++] = {q, p};
      }
      // Any other phase combination is a parasitic interferometer whose phase is not the
      // sequence's: on a moving platform it averages out, so it is left incoherent.
    }
  }
  return ps;
}

double half_contrast(const FringeShape<double>& f) { return 2.0 * std::hypot(f.z_re, f.z_im); }
double fringe_phase_rad(const FringeShape<double>& f) { return std::atan2(f.z_im, f.z_re); }

}  // namespace ramanbench::calibration
