// Partitioned pentadiagonal solver (diff_order 2) in the SPIKE / domain-decomposition style.
// The n unknowns are cut into K equal blocks, one per SIMD lane. Each block starts with a
// 2-row separator followed by its interior; the last few rows form a tail. Interiors are
// eliminated independently and in lockstep (the lanes of one register are different
// blocks), which leaves a small banded system on separators and tail (the Schur
// complement); its solution then couples the interiors back. This is Cholesky on a
// symmetric permutation of A, so it keeps the backward stability of the plain factorization
// while giving the CPU K independent dependency chains instead of one.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "banded_arena.hpp"
#include "banded_kernels.hpp"
#include "banded_penalty.hpp"
#include "banded_reference.hpp"

namespace ramanbench::spectra::detail {

class PartitionedPenta {
 public:
  // True when n is long enough for `lanes` blocks with a useful interior each.
  static bool feasible(std::size_t n, std::size_t lanes);
  // The partition kernels to use for n, nullptr when n is too short for them.
  static const PartitionKernels* choose(std::size_t n, const LaneKernels& kernels);

  // `scratch` (scratch_size doubles) holds the interior arrays; empty: allocate them here.
  // Callers that own a larger workspace pass a piece of it, so that one call makes one big
  // allocation (glibc then keeps reusing it instead of faulting fresh pages in every call).
  PartitionedPenta(std::size_t n, double lam, const LaneKernels& kernels, const PartitionKernels& part,
                   std::span<double> scratch = {});
  static std::size_t scratch_size(std::size_t n, std::size_t lanes) {
    return 5 * padded(((n - 2) / lanes - 2) * lanes);
  }
  // Move-only: the array pointers point into the scratch, which a move leaves in place.
  PartitionedPenta(PartitionedPenta&&) = default;
  PartitionedPenta& operator=(PartitionedPenta&&) = default;
  PartitionedPenta(const PartitionedPenta&) = delete;
  PartitionedPenta& operator=(const PartitionedPenta&) = delete;

  [[nodiscard]] std::size_t size() const { return n_; }
  [[nodiscard]] const LaneKernels& kernels() const { return *kernels_; }

  // The solver works in "layout order": block rows interleaved across lanes, then the tail.
  [[nodiscard]] std::size_t position(std::size_t i) const {
    return i < lanes_ * rows_ ? (i % rows_) * lanes_ + i / rows_ : i;
  }
  void to_layout(const double* global, double* layout) const;
  void from_layout(const double* layout, double* global) const;

  // (W + lam D'D) z = W y with w, y, z in layout order. False if not positive definite.
  bool solve(const double* w, const double* y, double* z);

 private:
  void assemble_reduced(const double* w, const double* y);

  const LaneKernels* kernels_;
  const PartitionKernels* part_;
  std::size_t n_;
  std::size_t lanes_;  // K blocks
  std::size_t rows_;   // m rows per block: 2 separator rows + interior
  std::size_t tail_;   // n - K * m trailing rows, >= 2 (they hold the last two, special rows)
  InteriorPenalty interior_;
  SecondDifferencePenalty penalty_;  // separator and tail entries
  std::vector<double> arena_;        // owned scratch when none was given
  double *l1_, *invd_, *f_, *fl0_, *fl1_;
  SymBanded reduced_;  // separators (2 per block) then tail, bandwidth 3
  std::vector<double> rhs_, coef_;
  std::vector<double> tips_;  // 15 x K, see interior_tips
};

}  // namespace ramanbench::spectra::detail
