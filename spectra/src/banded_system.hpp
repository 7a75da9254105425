// One Whittaker system (fixed n, lam, diff_order) behind whichever backend was chosen:
// the sequential reference or the partitioned lane solver. Callers work in the solver's
// layout order (a permutation of the points) so that weights, data and baseline never need
// reshuffling inside an iteration loop; only the input and the final baseline are permuted.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "banded_kernels.hpp"
#include "banded_partitioned.hpp"
#include "banded_reference.hpp"
#include "ramanbench/base/error.hpp"

namespace ramanbench::spectra::detail {

class PenalizedSolver {
 public:
  // Errc::unsupported if `backend` is not available on this CPU. With `scratch` of
  // scratch_size doubles the solver keeps its large arrays there (see PartitionedPenta).
  static Result<PenalizedSolver> create(std::size_t n, double lam, int diff_order, WhittakerBackend backend,
                                        std::span<double> scratch = {});
  static std::size_t scratch_size(std::size_t n, int diff_order, WhittakerBackend backend);

  [[nodiscard]] std::size_t size() const { return n_; }
  // The weight-update kernels that go with this backend (scalar ones for reference).
  [[nodiscard]] const LaneKernels& kernels() const { return *kernels_; }
  [[nodiscard]] bool partitioned() const { return partitioned_.has_value(); }

  void to_layout(std::span<const double> global, std::span<double> layout) const;
  void from_layout(std::span<const double> layout, std::span<double> global) const;

  // (W + lam D'D) z = W y, all in layout order. False if the matrix is not positive definite.
  bool solve(const double* w, const double* y, double* z);

 private:
  std::size_t n_ = 0;
  const LaneKernels* kernels_ = nullptr;
  std::optional<PartitionedPenta> partitioned_;
  SymBanded penalty_;  // reference path only
  SymBanded scratch_;
};

// The lane kernels for a concrete backend (automatic resolves to the best), or nullptr.
const LaneKernels* resolve_kernels(WhittakerBackend backend);

}  // namespace ramanbench::spectra::detail
