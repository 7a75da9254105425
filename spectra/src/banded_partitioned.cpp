// The partitioned solver's bookkeeping: layout, Schur complement on the separators and the
// tail, and the final coupling. The per-row work is in the lane kernels (banded_isa_*.cpp).
#include "banded_partitioned.hpp"

#include <algorithm>

namespace ramanbench::spectra::detail {
namespace {
constexpr std::size_t min_interior = 6;
}

bool PartitionedPenta::feasible(std::size_t n, std::size_t lanes) {
  return lanes > 0 && n >= 2 && (n - 2) / lanes >= min_interior + 2;
}

const PartitionKernels* PartitionedPenta::choose(std::size_t n, const LaneKernels& kernels) {
  return feasible(n, kernels.partition.lanes) ? &kernels.partition : nullptr;
}

PartitionedPenta::PartitionedPenta(std::size_t n, double lam, const LaneKernels& kernels, const PartitionKernels& part,
                                   std::span<double> scratch)
    : kernels_(&kernels),
      part_(&part),
      n_(n),
      lanes_(part.lanes),
      rows_((n - 2) / part.lanes),
      tail_(n - part.lanes * ((n - 2) / part.lanes)),
      interior_{6 * lam, -4 * lam, lam},
      penalty_{lam, n},
      arena_(scratch.empty() ? scratch_size(n, part.lanes) : 0),
      reduced_(2 * lanes_ + tail_, 3),
      rhs_(2 * lanes_ + tail_),
      coef_(4 * lanes_),
      tips_(15 * lanes_) {
  const std::size_t interior = padded((rows_ - 2) * lanes_);
  double* p = scratch.empty() ? arena_.data() : scratch.data();
  for (double** v : {&l1_, &invd_, &f_, &fl0_, &fl1_}) {
    *v = p;
    p += interior;
  }
}

// Row-major over the layout (contiguous writes, K sequential read streams).
void PartitionedPenta::to_layout(const double* global, double* layout) const {
  for (std::size_t r = 0; r < rows_; ++r) {
    double* dst = layout + r * lanes_;
    for (std::size_t p = 0; p < lanes_; ++p) dst[p] = global[p * rows_ + r];
  }
  std::copy(global + lanes_ * rows_, global + n_, layout + lanes_ * rows_);
}

void PartitionedPenta::from_layout(const double* layout, double* global) const {
  for (std::size_t r = 0; r < rows_; ++r) {
    const double* src = layout + r * lanes_;
    for (std::size_t p = 0; p < lanes_; ++p) global[p * rows_ + r] = src[p];
  }
  std::copy(layout + lanes_ * rows_, layout + n_, global + lanes_ * rows_);
}

// Reduced unknowns: separator of block p at 2p, 2p + 1; tail row j at 2K + j. Block p's
// interior couples its own separator (through E_L, top rows) to the next one (through E_R,
// bottom rows; for the last block the "next separator" is the first two tail rows):
//   S = A_ss - E_L' Z_L - E_R' Z_R - (E_L' Z_R and its transpose),  rhs = f_s - E' g,
// with Z_L = A_I^-1 E_L, Z_R = A_I^-1 E_R, g = A_I^-1 f_I from the interior kernels.
void PartitionedPenta::assemble_reduced(const double* w, const double* y) {
  const std::size_t K = lanes_;
  const double b = interior_.sub1;
  const double c = interior_.sub2;
  for (int k = 0; k <= 3; ++k) std::fill(reduced_.band(k), reduced_.band(k) + reduced_.size(), 0.0);
  std::fill(rhs_.begin(), rhs_.end(), 0.0);
  double* b0 = reduced_.band(0);
  double* b1 = reduced_.band(1);
  double* b2 = reduced_.band(2);
  double* b3 = reduced_.band(3);
  auto tip = [&](std::size_t k, std::size_t p) { return tips_[k * K + p]; };
  for (std::size_t p = 0; p < K; ++p) {
    const std::size_t s = 2 * p, nx = 2 * p + 2, gr = p * rows_;
    const double ga = tip(0, p), gb = tip(1, p), zl0a = tip(2, p), zl0b = tip(3, p), zl1a = tip(4, p), zl1b = tip(5, p),
                 zr0a = tip(6, p), zr0b = tip(7, p), zr1a = tip(8, p), zr1b = tip(9, p);
    const double gy = tip(10, p), gz = tip(11, p), zr0y = tip(12, p), zr0z = tip(13, p), zr1z = tip(14, p);
    // Own separator: rows p*m, p*m+1 of A (global entries: block 0 holds the first rows).
    const double w0 = w[p], w1 = w[K + p];
    b0[s] += w0 + penalty_.diag(gr) - c * zl0a;
    b0[s + 1] += w1 + penalty_.diag(gr + 1) - (b * zl1a + c * zl1b);
    b1[s + 1] += penalty_.sub1(gr + 1) - (b * zl0a + c * zl0b);
    rhs_[s] += w0 * y[p] - c * ga;
    rhs_[s + 1] += w1 * y[K + p] - (b * ga + c * gb);
    // Next separator through this interior's bottom rows.
    b0[nx] -= c * zr0y + b * zr0z;
    b0[nx + 1] -= c * zr1z;
    b1[nx + 1] -= c * zr0z;
    rhs_[nx] -= c * gy + b * gz;
    rhs_[nx + 1] -= c * gz;
    // Cross term between the two separators: row nx + i, column s + j is -(E_L' Z_R)[j][i].
    b2[nx] -= c * zr0a;
    b1[nx] -= b * zr0a + c * zr0b;
    b3[nx + 1] -= c * zr1a;
    b2[nx + 1] -= b * zr1a + c * zr1b;
  }
  const std::size_t t0 = K * rows_;
  for (std::size_t j = 0; j < tail_; ++j) {
    const std::size_t gi = t0 + j, ri = 2 * K + j;
    b0[ri] += w[gi] + penalty_.diag(gi);
    if (j >= 1) b1[ri] += penalty_.sub1(gi);
    if (j >= 2) b2[ri] += penalty_.sub2(gi);
    rhs_[ri] += w[gi] * y[gi];
  }
}

bool PartitionedPenta::solve(const double* w, const double* y, double* z) {
  const std::size_t K = lanes_;
  const std::size_t q = rows_ - 2;
  const PartitionKernels& k = *part_;
  k.interior_forward(w + 2 * K, y + 2 * K, interior_, q, l1_, invd_, f_, fl0_, fl1_);
  k.interior_tips(l1_, invd_, f_, fl0_, fl1_, interior_, q, tips_.data());
  assemble_reduced(w, y);
  if (!factor_solve_bw3(reduced_, rhs_)) return false;
  for (std::size_t p = 0; p < K; ++p) {
    coef_[p] = rhs_[2 * p];
    coef_[K + p] = rhs_[2 * p + 1];
    coef_[2 * K + p] = rhs_[2 * p + 2];
    coef_[3 * K + p] = rhs_[2 * p + 3];
    z[p] = rhs_[2 * p];
    z[K + p] = rhs_[2 * p + 1];
  }
  k.interior_solve(l1_, invd_, f_, fl0_, fl1_, interior_, coef_.data(), q, z + 2 * K);
  std::copy(rhs_.begin() + static_cast<std::ptrdiff_t>(2 * K), rhs_.end(), z + K * rows_);
  return true;
}

}  // namespace ramanbench::spectra::detail
