// The linear solvers under the Whittaker baselines: (W + lam * D'D) z = W y, with D the
// difference matrix of order d in index space. Several interchangeable implementations
// ("backends") give the same numbers to rounding; tests pin each one, callers use automatic.
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::spectra {

enum class WhittakerBackend {
  automatic,  // the fastest this CPU runs: avx512, else avx2, else scalar
  reference,  // one sequential LDL' factorization (any diff_order); the yardstick for the others
  scalar,     // partitioned solver in portable C++ (independent partitions give the CPU parallel work)
  avx2,       // partitioned solver, SIMD lanes on separate partitions (AVX2 + FMA)
  avx512,     // the same with AVX-512F lanes
};

std::string_view to_string(WhittakerBackend backend);

// True when this build and this CPU can run `backend` (reference and scalar always can).
bool backend_available(WhittakerBackend backend);

// The backend `automatic` resolves to on this CPU.
WhittakerBackend best_backend();

// The weighted Whittaker smoother: solves (W + lam * D'D) z = W y with W = diag(weights).
// Weights must be finite and >= 0 with at least diff_order + 1 of them non-zero (so that the
// matrix is positive definite). Backends other than reference handle diff_order == 2 and
// use the reference solver for other orders and for very short inputs.
Result<std::vector<double>> whittaker_smooth(std::span<const double> y, std::span<const double> weights, double lam,
                                             int diff_order = 2,
                                             WhittakerBackend backend = WhittakerBackend::automatic);

}  // namespace ramanbench::spectra
