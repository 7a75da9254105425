// AVX2 + FMA instantiation of the lane kernels (4 doubles per register). Compiled for the
// baseline target except inside the target region below; callers reach it only through
// avx2_kernels(), which checks the CPU first.
#include <immintrin.h>

#include <cstddef>
#include <cstdint>

#include "banded_kernels.hpp"

#include "fp_contract_off.hpp"  // LAPACK's rounding: no implicit FMA below

#if defined(__x86_64__) || defined(__i386__)
#define RAMANBENCH_HAVE_AVX2_KERNELS 1
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2,fma"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#endif

namespace ramanbench::spectra::detail {
namespace {

struct Avx2Vec {
  using reg = __m256d;
  static constexpr std::size_t width = 4;
  static reg load(const double* p) { return _mm256_loadu_pd(p); }
  static void store(double* p, reg v) { _mm256_storeu_pd(p, v); }
  static reg set1(double x) { return _mm256_set1_pd(x); }
  static reg zero() { return _mm256_setzero_pd(); }
  static reg add(reg a, reg b) { return _mm256_add_pd(a, b); }
  static reg sub(reg a, reg b) { return _mm256_sub_pd(a, b); }
  static reg mul(reg a, reg b) { return _mm256_mul_pd(a, b); }
  static reg div(reg a, reg b) { return _mm256_div_pd(a, b); }
  static reg fmadd(reg a, reg b, reg c) { return _mm256_fmadd_pd(a, b, c); }
  static reg fnmadd(reg a, reg b, reg c) { return _mm256_fnmadd_pd(a, b, c); }
  // AVX2 has no double-precision reciprocal estimate; the divider is pipelined enough.
  static reg recip(reg d) { return _mm256_div_pd(_mm256_set1_pd(1.0), d); }
  static reg sqrt(reg a) { return _mm256_sqrt_pd(a); }
  static reg min(reg a, reg b) { return _mm256_min_pd(a, b); }
  static reg lt(reg a, reg b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
  static reg select(reg m, reg if_false, reg if_true) { return _mm256_blendv_pd(if_false, if_true, m); }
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

// exp(x) = 2^k e^r with k = round(x / ln2); 2^k is built in the exponent field, so the
// argument is clamped to where that field is valid and the ends are patched to 0 and inf.
inline __attribute__((always_inline)) Avx2Vec::reg Avx2Vec::exp(reg x) {
  const reg lo = _mm256_set1_pd(-708.39);
  const reg hi = _mm256_set1_pd(709.78);
  const reg xc = _mm256_min_pd(_mm256_max_pd(x, lo), hi);
  const reg k = _mm256_round_pd(_mm256_mul_pd(xc, _mm256_set1_pd(1.4426950408889634)),
                                _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  reg r = _mm256_fnmadd_pd(k, _mm256_set1_pd(0.6931471805599453), xc);
  r = _mm256_fnmadd_pd(k, _mm256_set1_pd(2.3190468138462996e-17), r);
  const reg p = exp_reduced<Avx2Vec>(r);
  // Adding 1.5 * 2^52 puts the integer k in the low mantissa bits.
  const reg magic = _mm256_set1_pd(6755399441055744.0);
  const __m256i ki = _mm256_sub_epi64(_mm256_castpd_si256(_mm256_add_pd(k, magic)), _mm256_castpd_si256(magic));
  const __m256i bits = _mm256_slli_epi64(_mm256_add_epi64(ki, _mm256_set1_epi64x(1023)), 52);
  reg out = _mm256_mul_pd(p, _mm256_castsi256_pd(bits));
  out = _mm256_blendv_pd(out, _mm256_setzero_pd(), _mm256_cmp_pd(x, lo, _CMP_LT_OQ));
  out = _mm256_blendv_pd(out, _mm256_set1_pd(__builtin_inf()), _mm256_cmp_pd(x, hi, _CMP_GT_OQ));
  return out;
}

const LaneKernels* avx2_kernels_unchecked() {
  static const LaneKernels table = make_lane_kernels<Avx2Vec, 4, 2>(WhittakerBackend::avx2);
  return &table;
}

}  // namespace
}  // namespace ramanbench::spectra::detail

#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
#endif  // x86

namespace ramanbench::spectra::detail {

const LaneKernels* avx2_kernels() {
#ifdef RAMANBENCH_HAVE_AVX2_KERNELS
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return avx2_kernels_unchecked();
#endif
  return nullptr;
}

}  // namespace ramanbench::spectra::detail
