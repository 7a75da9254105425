// The ISA-neutral face of the SIMD kernels: a table of plain function pointers that each
// instruction-set translation unit (scalar, AVX2, AVX-512) fills from the same templates.
// Arrays are "lane-interleaved": element (row r, lane j) lives at r * lanes + j, so one SIMD
// register holds the same row of several independent systems (partitions or spectra).
#pragma once

#include <cstddef>

#include "ramanbench/spectra/banded_solver.hpp"

// Fully unrolls the loops over the G interleaved registers, so their per-register state stays
// in registers (left rolled at -O2, it lives on the stack and every recurrence step pays a
// store-to-load round trip).
#define RAMANBENCH_UNROLL_LANES _Pragma("GCC unroll 16")

namespace ramanbench::spectra::detail {

// Row-dependent entries of lam * D'D (diff_order 2), one scalar per row shared by all lanes.
struct PenaltyRows {
  const double* diag = nullptr;  // A[r][r] without the weight
  const double* sub1 = nullptr;  // A[r][r-1]
  const double* sub2 = nullptr;  // A[r][r-2]
};

// Constant entries of lam * D'D away from the ends: 6 lam, -4 lam, lam.
struct InteriorPenalty {
  double diag = 0;
  double sub1 = 0;
  double sub2 = 0;
};

// The partitioned-solver kernels for one lane count (one interleave factor G). Interior
// blocks of `rows` rows, one per lane, constant penalty: forward factors and substitutes
// three columns (rhs and the two couplings to the separator above); tips runs the backward
// sweep of g, ZL0, ZL1, ZR0, ZR1 keeping only the rows the reduced system needs; solve
// writes the block's solution once the separators are known (see banded_lanes_impl.hpp).
struct PartitionKernels {
  std::size_t lanes = 0;
  void (*interior_forward)(const double* w, const double* y, InteriorPenalty pen, std::size_t rows, double* l1,
                           double* invd, double* f, double* fl0, double* fl1) = nullptr;
  void (*interior_tips)(const double* l1, const double* invd, const double* f, const double* fl0, const double* fl1,
                        InteriorPenalty pen, std::size_t rows, double* tips) = nullptr;
  void (*interior_solve)(const double* l1, const double* invd, const double* f, const double* fl0, const double* fl1,
                         InteriorPenalty pen, const double* coef, std::size_t rows, double* z) = nullptr;
};

struct LaneKernels {
  WhittakerBackend backend = WhittakerBackend::scalar;
  std::size_t width = 1;        // doubles per register
  std::size_t batch_lanes = 1;  // lanes per row of the batch kernels

  // Batch: every lane is its own system of `rows` rows, rhs = w * y. Forward pass factors
  // and substitutes; the backward pass writes z. `fwd` may alias `z`.
  void (*batch_forward)(const double* w, const double* y, PenaltyRows pen, std::size_t rows, double* l1, double* invd,
                        double* fwd) = nullptr;
  void (*batch_backward)(const double* l1, const double* invd, const double* fwd, const double* sub2, std::size_t rows,
                         double* z) = nullptr;

  // Batch, LAPACK order: LAPACK's Cholesky factor bit for bit in every lane (no FMA), then
  // accurate triangular solves, as lapack_penta_smooth in banded_lapack.cpp. Scratch c0, c1,
  // c2 hold the factor; `z` receives the solution.
  void (*batch_lapack)(const double* w, const double* y, PenaltyRows pen, std::size_t rows, double* c0, double* c1,
                       double* c2, double* z) = nullptr;

  // Partitioned solver. (A second, wider interleave for long inputs measured slower on
  // AVX-512: the extra chains do not pay for the register spills and the larger reduced system.)
  PartitionKernels partition;

  // Weight updates over `rows` x `lanes` interleaved arrays (lanes a multiple of width), with
  // per-lane parameters and per-lane sums written to the output arrays (length lanes).
  // r = y - z throughout.
  void (*neg_stats)(const double* y, const double* z, std::size_t rows, std::size_t lanes, double* count,
                    double* sum_neg, double* sum_all) = nullptr;
  // One pass for count, sum of (r - shift) and sum of (r - shift)^2 over r < 0, and the sum of
  // all r: mean and variance follow without a second pass; a shift near the mean (the last
  // iteration's) keeps the variance free of cancellation.
  void (*neg_moments)(const double* y, const double* z, std::size_t rows, std::size_t lanes, const double* shift,
                      double* count, double* sum_dev, double* sum_sq, double* sum_all) = nullptr;
  // New weights go to w_new (may alias w_old), with per-lane sums of (new - old)^2, old^2.
  // asls: w = p where y > z else 1 - p.
  void (*weights_asls)(const double* y, const double* z, const double* w_old, double* w_new, std::size_t rows,
                       std::size_t lanes, double p, double* diff_sq, double* old_sq) = nullptr;
  // logistic: w = 1 / (1 + exp(scale * (r - offset))) (arpls, aspls).
  void (*weights_logistic)(const double* y, const double* z, const double* w_old, double* w_new, std::size_t rows,
                           std::size_t lanes, const double* offset, const double* scale, double* diff_sq,
                           double* old_sq) = nullptr;
  // airpls: w = exp(-scale * r) where r < 0, else 0.
  void (*weights_airpls)(const double* y, const double* z, const double* w_old, double* w_new, std::size_t rows,
                         std::size_t lanes, const double* scale, double* diff_sq, double* old_sq) = nullptr;
};

const LaneKernels& scalar_kernels();
// nullptr when the build or the CPU lacks the instruction set.
const LaneKernels* avx2_kernels();
const LaneKernels* avx512_kernels();

// The table for a backend other than reference/automatic; nullptr if unavailable.
const LaneKernels* kernels_for(WhittakerBackend backend);

}  // namespace ramanbench::spectra::detail
