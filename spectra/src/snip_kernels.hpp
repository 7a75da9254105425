// The SNIP clipping pass, one window half-width k over the padded array: the only hot loop
// of snip(). Kept apart so it can be compiled for AVX-512, AVX2 and the baseline ISA and picked
// at run time (no -march for the whole project).
#pragma once

#include <cstddef>

namespace ramanbench::spectra::detail {

struct SnipPass {
  const double* cur = nullptr;     // previous pass, length m
  double* next = nullptr;          // written for j in [begin, end)
  const double* smooth = nullptr;  // moving average of cur, or nullptr
  std::size_t m = 0;
  std::size_t k = 0;
  int filter_order = 2;
  std::size_t begin = 0;  // k <= begin <= end <= m - k
  std::size_t end = 0;
};

// Baseline x86-64 (SSE2) or portable C++.
void snip_pass_generic(const SnipPass& p);
// AVX2 (4 doubles per instruction); only call when the CPU has AVX2.
void snip_pass_avx2(const SnipPass& p);
// AVX-512F (8 doubles per instruction); only call when the CPU has AVX-512F.
void snip_pass_avx512(const SnipPass& p);
// Picks the widest of the above that this CPU runs.
void snip_pass(const SnipPass& p);

// All clipping passes over the padded array `a` (length m), `b` being scratch of the same
// length; returns whichever of the two holds the result. Windows run 1..half_window, or back
// down when `decreasing`; `smooth` (length m) is the moving-average scratch when
// smooth_half_window > 0.
//
// snip_passes_pipelined does the increasing, unsmoothed case (pybaselines' default) in one
// sweep: pass k may compute position j as soon as pass k-1 has reached j + k, so all passes
// advance together in chunks and the data are read from L1 instead of once per pass from L2.
// Two buffers suffice because k never decreases: pass k+1 only overwrites values of pass
// k-1 that pass k has already consumed.
double* snip_passes_per_window(double* a, double* b, double* smooth, std::size_t m, int half_window, bool decreasing,
                               std::size_t smooth_half_window, int filter_order);
double* snip_passes_pipelined(double* a, double* b, std::size_t m, int half_window, int filter_order,
                              std::size_t chunk = 2048);

}  // namespace ramanbench::spectra::detail
