// Finite, detuned Raman pulses and the fringe they produce (docs/calibration.md, "Finite pulses and the path sum").
// Each pulse is an effective two-level rotation with area theta and detuning angle d; the
// interferometer is the sum over atom paths: paths that end in |2> at the same place add
// coherently, the rest add incoherently. The result is the fringe shape
//   P_ps(dphi) = offset - 2 Re(Z) cos(dphi) + 2 Im(Z) sin(dphi),   C/2 = 2|Z|,
// in the project's sign convention P = P0 - (C/2) cos(dphi) (a pi relative to the raw path
// phase). Templated on the scalar so the EKF can differentiate it automatically.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "ramanbench/calibration/sequence.hpp"

namespace ramanbench::calibration {

template <class T>
struct Cplx {
  T re, im;
};
template <class T>
inline Cplx<T> operator*(const Cplx<T>& a, const Cplx<T>& b) {
  return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}
template <class T>
inline Cplx<T> conj(const Cplx<T>& a) {
  return {a.re, T(-a.im)};
}

// Stay amplitude a = cos(W/2) + i (d/W) sin(W/2) and kick amplitude b = -i (theta/W) sin(W/2),
// W = sqrt(theta^2 + d^2) (the laser phase is carried separately, in dphi).
template <class T>
struct PulseAmplitudes {
  Cplx<T> stay, kick;
};
template <class T>
PulseAmplitudes<T> pulse_amplitudes(const T& theta, const T& d) {
  using std::cos, std::sin, std::sqrt;
  const T W = sqrt(theta * theta + d * d);
  const T s = sin(W / 2.0);
  return {{cos(W / 2.0), T(d / W * s)}, {T(0.0 * W), T(-theta / W * s)}};
}

// Which paths exist and which of them interfere, for one sequence (computed once).
struct PathStructure {
  struct Path {
    std::array<bool, k_max_pulses> flip{};  // the pulse kicks the atom (changes its state)
  };
  struct Pair {
    std::size_t p = 0, q = 0;  // Z gets A_p conj(A_q)
  };
  std::size_t pulses = 0;
  std::array<Path, 8> paths{};  // every path that ends in |2> (2^(n-1) of them)
  std::size_t path_count = 0;
  std::array<Pair, 28> fringe_pairs{};  // same place, phase difference +w: the fringe
  std::size_t fringe_count = 0;
  std::array<Pair, 28> constant_pairs{};  // same place, same laser phase: a constant term
  std::size_t constant_count = 0;
};

PathStructure make_path_structure(const PulseSequence& seq);

template <class T>
struct FringeShape {
  T offset;  // P at dphi = +-pi/2 (the incoherent and constant parts)
  T z_re;    // Z = sum of A_p conj(A_q) over the fringe pairs
  T z_im;
};

template <class T>
FringeShape<T> fringe_shape(const PathStructure& ps, const std::array<T, k_max_pulses>& theta,
                            const std::array<T, k_max_pulses>& d) {
  std::array<PulseAmplitudes<T>, k_max_pulses> amp;
  for (std::size_t i = 0; i < ps.pulses; ++i) amp[i] = pulse_amplitudes(theta[i], d[i]);
  std::array<Cplx<T>, 8> A;
  T incoherent = T(0.0 * theta[0]);
  for (std::size_t k = 0; k < ps.path_count; ++k) {
    bool upper = false;
    Cplx<T> a{T(1.0 + 0.0 * theta[0]), T(0.0 * theta[0])};
    for (std::size_t i = 0; i < ps.pulses; ++i) {
      const Cplx<T>& base = ps.paths[k].flip[i] ? amp[i].kick : amp[i].stay;
      a = a * (upper ? conj(base) : base);
      if (ps.paths[k].flip[i]) upper = !upper;
    }
    A[k] = a;
    incoherent = incoherent + a.re * a.re + a.im * a.im;
  }
  FringeShape<T> out{incoherent, T(0.0 * theta[0]), T(0.0 * theta[0])};
  for (std::size_t j = 0; j < ps.constant_count; ++j) {
    const Cplx<T> z = A[ps.constant_pairs[j].p] * conj(A[ps.constant_pairs[j].q]);
    out.offset = out.offset + 2.0 * z.re;
  }
  for (std::size_t j = 0; j < ps.fringe_count; ++j) {
    const Cplx<T> z = A[ps.fringe_pairs[j].p] * conj(A[ps.fringe_pairs[j].q]);
    out.z_re = out.z_re + z.re;
    out.z_im = out.z_im + z.im;
  }
  return out;
}

// Probability of |2> for one fringe shape at interferometer phase dphi (project convention).
template <class T>
T fringe_probability(const FringeShape<T>& f, const T& dphi) {
  using std::cos, std::sin;
  return f.offset - 2.0 * f.z_re * cos(dphi) + 2.0 * f.z_im * sin(dphi);
}

// Plain-double helpers for tests and reports: C/2 = 2|Z| and the fringe phase arg(Z).
double half_contrast(const FringeShape<double>& f);
double fringe_phase_rad(const FringeShape<double>& f);

}  // namespace ramanbench::calibration
