// The portable instantiation of the lane kernels: plain doubles, no instruction-set
// extensions. Several partitions interleaved per row still give the CPU independent
// recurrences to overlap, so this is faster than the sequential reference on any machine.
#include <cmath>
#include <cstddef>

#include "banded_kernels.hpp"

#include "fp_contract_off.hpp"  // LAPACK's rounding: no implicit FMA below

namespace ramanbench::spectra::detail {
namespace {

struct ScalarVec {
  using reg = double;
  static constexpr std::size_t width = 1;
  static reg load(const double* p) { return *p; }
  static void store(double* p, reg v) { *p = v; }
  static reg set1(double x) { return x; }
  static reg zero() { return 0.0; }
  static reg add(reg a, reg b) { return a + b; }
  static reg sub(reg a, reg b) { return a - b; }
  static reg mul(reg a, reg b) { return a * b; }
  static reg div(reg a, reg b) { return a / b; }
  // Without guaranteed FMA hardware, std::fma could be a slow library call.
  static reg fmadd(reg a, reg b, reg c) { return a * b + c; }
  static reg fnmadd(reg a, reg b, reg c) { return c - a * b; }
  static reg recip(reg d) { return 1.0 / d; }
  static reg sqrt(reg a) { return std::sqrt(a); }
  static reg min(reg a, reg b) { return b < a ? b : a; }
  static bool lt(reg a, reg b) { return a < b; }
  static reg select(bool m, reg if_false, reg if_true) { return m ? if_true : if_false; }
  static reg exp(reg x) { return std::exp(x); }
};

}  // namespace
}  // namespace ramanbench::spectra::detail

#include "banded_lanes_impl.hpp"
#include "banded_lapack_lanes_impl.hpp"
#include "whittaker_lanes_impl.hpp"
#include "lane_kernel_table.hpp"

namespace ramanbench::spectra::detail {

const LaneKernels& scalar_kernels() {
  static const LaneKernels table = make_lane_kernels<ScalarVec, 4, 8>(WhittakerBackend::scalar);
  return table;
}

}  // namespace ramanbench::spectra::detail
