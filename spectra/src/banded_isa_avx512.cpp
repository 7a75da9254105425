// AVX-512F instantiation of the lane kernels (8 doubles per register). Same rules as the
// AVX2 file: only the target region is compiled for AVX-512, reached after a CPU check.
#include <immintrin.h>

#include <cstddef>

#include "banded_kernels.hpp"

#include "fp_contract_off.hpp"  // LAPACK's rounding: no implicit FMA below

#if defined(__x86_64__)
#define RAMANBENCH_HAVE_AVX512_KERNELS 1
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx512f")
#endif

namespace ramanbench::spectra::detail {
namespace {

// GCC 12 warns (-Wmaybe-uninitialized) inside the unmasked forms of several intrinsics,
// which start from an undefined register; the zero-masked forms with a full mask do not.
constexpr __mmask8 all = 0xFF;

struct Avx512Vec {
  using reg = __m512d;
  static constexpr std::size_t width = 8;
  static reg load(const double* p) { return _mm512_loadu_pd(p); }
  static void store(double* p, reg v) { _mm512_storeu_pd(p, v); }
  static reg set1(double x) { return _mm512_set1_pd(x); }
  static reg zero() { return _mm512_setzero_pd(); }
  static reg add(reg a, reg b) { return _mm512_add_pd(a, b); }
  static reg sub(reg a, reg b) { return _mm512_sub_pd(a, b); }
  static reg mul(reg a, reg b) { return _mm512_mul_pd(a, b); }
  static reg div(reg a, reg b) { return _mm512_div_pd(a, b); }
  static reg fmadd(reg a, reg b, reg c) { return _mm512_fmadd_pd(a, b, c); }
  static reg fnmadd(reg a, reg b, reg c) { return _mm512_fnmadd_pd(a, b, c); }
  // 14-bit estimate r with e = 1 - d r, then 1/d = r / (1 - e) ~ r (1 + e)(1 + e^2): error
  // e^4 ~ 2^-56, about an ulp, at a fraction of the divider's throughput cost, and with one
  // FMA less on the dependency chain than two Newton steps (the factorization waits on it).
  static reg recip(reg d) {
    const reg r = _mm512_maskz_rcp14_pd(all, d);
    const reg e = _mm512_fnmadd_pd(d, r, _mm512_set1_pd(1.0));
    const reg t = _mm512_fmadd_pd(r, e, r);
    return _mm512_fmadd_pd(t, _mm512_mul_pd(e, e), t);
  }
  static reg sqrt(reg a) { return _mm512_maskz_sqrt_pd(all, a); }
  static reg min(reg a, reg b) { return _mm512_maskz_min_pd(all, a, b); }
  static __mmask8 lt(reg a, reg b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
  static reg select(__mmask8 m, reg if_false, reg if_true) { return _mm512_mask_blend_pd(m, if_false, if_true); }
  static reg exp(reg x);
};

}  // namespace
}  // namespace ramanbench::spectra::detail

#include "banded_lanes_impl.hpp"
#include "banded_lapack_lanes_impl.hpp"
#include "whittaker_lanes_impl.hpp"
#include "lane_kernel_table.hpp"

namespace ramanbench::spectra::detail {
namespace {

// exp(x) = 2^k e^r with k = round(x / ln2); vscalefpd applies 2^k with correct overflow,
// underflow and subnormal results, so only the argument range of k needs a clamp.
inline __attribute__((always_inline)) Avx512Vec::reg Avx512Vec::exp(reg x) {
  const reg xc = _mm512_maskz_min_pd(all, _mm512_maskz_max_pd(all, x, _mm512_set1_pd(-800.0)), _mm512_set1_pd(800.0));
  const reg k = _mm512_maskz_roundscale_pd(all, _mm512_mul_pd(xc, _mm512_set1_pd(1.4426950408889634)),
                                           _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  reg r = _mm512_fnmadd_pd(k, _mm512_set1_pd(0.6931471805599453), xc);
  r = _mm512_fnmadd_pd(k, _mm512_set1_pd(2.3190468138462996e-17), r);
  return _mm512_maskz_scalef_pd(all, exp_reduced<Avx512Vec>(r), k);
}

const LaneKernels* avx512_kernels_unchecked() {
  static const LaneKernels table = make_lane_kernels<Avx512Vec, 2, 2>(WhittakerBackend::avx512);
  return &table;
}

}  // namespace
}  // namespace ramanbench::spectra::detail

#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
#endif  // x86-64

namespace ramanbench::spectra::detail {

const LaneKernels* avx512_kernels() {
#ifdef RAMANBENCH_HAVE_AVX512_KERNELS
  if (__builtin_cpu_supports("avx512f")) return avx512_kernels_unchecked();
#endif
  return nullptr;
}

}  // namespace ramanbench::spectra::detail
