// Backend choice, the public solver API (banded_solver.hpp) and PenalizedSolver.
#include "banded_system.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "banded_lapack.hpp"
#include "ramanbench/spectra/banded_solver.hpp"

namespace ramanbench::spectra {

std::string_view to_string(WhittakerBackend backend) {
  switch (backend) {
    case WhittakerBackend::automatic: return "automatic";
    case WhittakerBackend::reference: return "reference";
    case WhittakerBackend::scalar: return "scalar";
    case WhittakerBackend::avx2: return "avx2";
    case WhittakerBackend::avx512: return "avx512";
  }
  return "unknown";
}

bool backend_available(WhittakerBackend backend) {
  switch (backend) {
    case WhittakerBackend::automatic:
    case WhittakerBackend::reference:
    case WhittakerBackend::scalar: return true;
    case WhittakerBackend::avx2: return detail::avx2_kernels() != nullptr;
    case WhittakerBackend::avx512: return detail::avx512_kernels() != nullptr;
  }
  return false;
}

WhittakerBackend best_backend() { return detail::resolve_kernels(WhittakerBackend::automatic)->backend; }

Result<std::vector<double>> whittaker_smooth(std::span<const double> y, std::span<const double> weights, double lam,
                                             int diff_order, WhittakerBackend backend) {
  if (weights.size() != y.size()) {
    return fail(Errc::invalid_argument, fmt::format("weights: {} values for {} data points", weights.size(), y.size()));
  }
  if (!(lam > 0) || !std::isfinite(lam))
    return fail(Errc::invalid_argument, fmt::format("lam: must be > 0, got {}", lam));
  if (diff_order < 1 || diff_order > detail::max_diff_order) {
    return fail(Errc::invalid_argument,
                fmt::format("diff_order: must be in [1, {}], got {}", detail::max_diff_order, diff_order));
  }
  if (y.size() < static_cast<std::size_t>(diff_order) + 1) {
    return fail(Errc::invalid_argument,
                fmt::format("y: {} points, diff_order {} needs at least {}", y.size(), diff_order, diff_order + 1));
  }
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i])) return fail(Errc::invalid_argument, fmt::format("y[{}]: not finite", i));
    if (!std::isfinite(weights[i]) || weights[i] < 0) {
      return fail(Errc::invalid_argument, fmt::format("weights[{}]: must be finite and >= 0", i));
    }
  }
  auto solver = detail::PenalizedSolver::create(y.size(), lam, diff_order, backend);
  if (!solver) return tl::unexpected(solver.error());
  const std::size_t n = y.size();
  std::vector<double> wl(n), yl(n), zl(n), z(n);
  solver->to_layout(weights, wl);
  solver->to_layout(y, yl);
  if (!solver->solve(wl.data(), yl.data(), zl.data())) {
    return fail(Errc::numerical, "whittaker_smooth: system not positive definite (too few non-zero weights)");
  }
  solver->from_layout(zl, z);
  return z;
}

namespace detail {

const LaneKernels* kernels_for(WhittakerBackend backend) {
  switch (backend) {
    case WhittakerBackend::scalar: return &scalar_kernels();
    case WhittakerBackend::avx2: return avx2_kernels();
    case WhittakerBackend::avx512: return avx512_kernels();
    case WhittakerBackend::automatic:
    case WhittakerBackend::reference: return nullptr;
  }
  return nullptr;
}

const LaneKernels* resolve_kernels(WhittakerBackend backend) {
  if (backend == WhittakerBackend::reference) return &scalar_kernels();
  if (backend != WhittakerBackend::automatic) return kernels_for(backend);
  if (const auto* k = avx512_kernels()) return k;
  if (const auto* k = avx2_kernels()) return k;
  return &scalar_kernels();
}

namespace {
const PartitionKernels* partition_for(std::size_t n, int diff_order, WhittakerBackend backend, const LaneKernels& k) {
  if (backend == WhittakerBackend::reference || diff_order != 2) return nullptr;
  return PartitionedPenta::choose(n, k);
}
}  // namespace

std::size_t PenalizedSolver::scratch_size(std::size_t n, int diff_order, WhittakerBackend backend) {
  const LaneKernels* k = resolve_kernels(backend);
  const PartitionKernels* part = k != nullptr ? partition_for(n, diff_order, backend, *k) : nullptr;
  return part != nullptr ? PartitionedPenta::scratch_size(n, part->lanes) : 0;
}

Result<PenalizedSolver> PenalizedSolver::create(std::size_t n, double lam, int diff_order, WhittakerBackend backend,
                                                std::span<double> scratch) {
  const LaneKernels* k = resolve_kernels(backend);
  if (k == nullptr) {
    return fail(Errc::unsupported, fmt::format("backend {}: not available on this CPU", to_string(backend)));
  }
  PenalizedSolver s;
  s.n_ = n;
  s.kernels_ = k;
  if (const PartitionKernels* part = partition_for(n, diff_order, backend, *k)) {
    s.partitioned_.emplace(n, lam, *k, *part, scratch);
  } else {
    s.penalty_ = difference_penalty(n, diff_order, lam);
    s.scratch_ = SymBanded(n, diff_order);
  }
  return s;
}

void PenalizedSolver::to_layout(std::span<const double> global, std::span<double> layout) const {
  if (partitioned_) {
    partitioned_->to_layout(global.data(), layout.data());
  } else {
    std::copy(global.begin(), global.end(), layout.begin());
  }
}

void PenalizedSolver::from_layout(std::span<const double> layout, std::span<double> global) const {
  if (partitioned_) {
    partitioned_->from_layout(layout.data(), global.data());
  } else {
    std::copy(layout.begin(), layout.end(), global.begin());
  }
}

bool PenalizedSolver::solve(const double* w, const double* y, double* z) {
  if (partitioned_) return partitioned_->solve(w, y, z);
  return lapack_cholesky_smooth(penalty_, std::span<const double>(w, n_), std::span<const double>(y, n_),
                                std::span<double>(z, n_), scratch_);
}

}  // namespace detail
}  // namespace ramanbench::spectra
