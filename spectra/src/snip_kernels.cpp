// SNIP clipping pass: scalar reference, AVX2 and AVX-512 versions, dispatched with
// __builtin_cpu_supports. Both evaluate the same expressions in the same order as
// pybaselines' NumPy code (no FMA contraction), so they agree to the last bit.
#include "snip_kernels.hpp"

#include <algorithm>
#include <cstdint>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define RAMANBENCH_SNIP_X86 1
#endif

namespace ramanbench::spectra::detail {

namespace {

// Scalar body for point j; shared by the generic loop and the vector loops' tails.
template <int Order>
inline double clip_value(const SnipPass& p, std::size_t j) {
  const double* b = p.cur;
  const std::size_t k = p.k;
  const double outer = b[j - k] + b[j + k];
  double f = outer / 2;
  if constexpr (Order >= 4) {
    const std::size_t k2 = k / 2;
    f = std::max(f, (-outer + 4 * (b[j - k2] + b[j + k2])) / 6);
  }
  if constexpr (Order >= 6) {
    const std::size_t k3 = k / 3, k23 = 2 * k / 3;
    f = std::max(f, (outer - 6 * (b[j - k23] + b[j + k23]) + 15 * (b[j - k3] + b[j + k3])) / 20);
  }
  if constexpr (Order >= 8) {
    const std::size_t k2 = k / 2, k4 = k / 4, k34 = 3 * k / 4;
    f = std::max(
        f, (-outer + 8 * (b[j - k34] + b[j + k34]) - 28 * (b[j - k2] + b[j + k2]) + 56 * (b[j - k4] + b[j + k4])) / 70);
  }
  const double keep = p.smooth ? p.smooth[j] : b[j];
  return b[j] > f ? f : keep;
}

template <int Order>
void generic_loop(const SnipPass& p) {
  for (std::size_t j = p.begin; j < p.end; ++j) p.next[j] = clip_value<Order>(p, j);
}

#ifdef RAMANBENCH_SNIP_X86
// b[j-off] + b[j+off] for four consecutive j.
__attribute__((target("avx2"))) inline __m256d pair_sum(const double* b, std::size_t j, std::size_t off) {
  return _mm256_add_pd(_mm256_loadu_pd(b + j - off), _mm256_loadu_pd(b + j + off));
}

// max(a, b) as np.maximum for finite values; _mm256_max_pd returns b on ties, same value.
template <int Order>
__attribute__((target("avx2"))) void avx2_loop(const SnipPass& p) {
  const double* b = p.cur;
  const std::size_t k = p.k;
  const std::size_t end = p.end;
  const __m256d half = _mm256_set1_pd(0.5);
  const __m256d sign = _mm256_set1_pd(-0.0);  // xor flips the sign exactly as unary minus
  const __m256d c4 = _mm256_set1_pd(4), c6 = _mm256_set1_pd(6), c8 = _mm256_set1_pd(8);
  const __m256d c15 = _mm256_set1_pd(15), c20 = _mm256_set1_pd(20), c28 = _mm256_set1_pd(28);
  const __m256d c56 = _mm256_set1_pd(56), c70 = _mm256_set1_pd(70);
  const std::size_t k2 = k / 2, k3 = k / 3, k23 = 2 * k / 3, k4 = k / 4, k34 = 3 * k / 4;
  std::size_t j = p.begin;
  for (; j < end && reinterpret_cast<std::uintptr_t>(p.next + j) % 32 != 0; ++j) p.next[j] = clip_value<Order>(p, j);
  for (; j + 4 <= end; j += 4) {
    const __m256d outer = pair_sum(b, j, k);
    // x / 2 == x * 0.5 exactly, so the multiply matches NumPy's division bit for bit.
    __m256d f = _mm256_mul_pd(outer, half);
    if constexpr (Order >= 4) {
      const __m256d f4 =
          _mm256_div_pd(_mm256_add_pd(_mm256_xor_pd(outer, sign), _mm256_mul_pd(c4, pair_sum(b, j, k2))), c6);
      f = _mm256_max_pd(f, f4);
    }
    if constexpr (Order >= 6) {
      const __m256d f6 = _mm256_div_pd(_mm256_add_pd(_mm256_sub_pd(outer, _mm256_mul_pd(c6, pair_sum(b, j, k23))),
                                                     _mm256_mul_pd(c15, pair_sum(b, j, k3))),
                                       c20);
      f = _mm256_max_pd(f, f6);
    }
    if constexpr (Order >= 8) {
      const __m256d f8 = _mm256_div_pd(
          _mm256_add_pd(_mm256_sub_pd(_mm256_add_pd(_mm256_xor_pd(outer, sign), _mm256_mul_pd(c8, pair_sum(b, j, k34))),
                                      _mm256_mul_pd(c28, pair_sum(b, j, k2))),
                        _mm256_mul_pd(c56, pair_sum(b, j, k4))),
          c70);
      f = _mm256_max_pd(f, f8);
    }
    const __m256d v = _mm256_loadu_pd(b + j);
    const __m256d keep = p.smooth ? _mm256_loadu_pd(p.smooth + j) : v;
    const __m256d clipped = _mm256_cmp_pd(v, f, _CMP_GT_OQ);
    _mm256_storeu_pd(p.next + j, _mm256_blendv_pd(keep, f, clipped));
  }
  for (; j < end; ++j) p.next[j] = clip_value<Order>(p, j);
}

// b[j-off] + b[j+off] for eight consecutive j.
__attribute__((target("avx512f"))) inline __m512d pair_sum8(const double* b, std::size_t j, std::size_t off) {
  return _mm512_add_pd(_mm512_loadu_pd(b + j - off), _mm512_loadu_pd(b + j + off));
}

// A product the compiler may not fuse with the following add: AVX-512F carries FMA, and
// GCC contracts a*b+c by default in C++, which would change the rounding of pybaselines'
// separate multiply and add. The empty asm makes the product an opaque register value.
__attribute__((target("avx512f"))) inline __m512d product8(__m512d a, __m512d b) {
  __m512d r = _mm512_mul_pd(a, b);
  __asm__("" : "+v"(r));
  return r;
}

// max(a, b) by compare and blend: GCC 12's _mm512_max_pd trips -Wmaybe-uninitialized in
// its own header. Same value as np.maximum for finite input.
__attribute__((target("avx512f"))) inline __m512d max8(__m512d a, __m512d b) {
  return _mm512_mask_blend_pd(_mm512_cmp_pd_mask(a, b, _CMP_LT_OQ), a, b);
}

// -x by flipping the sign bit (AVX-512F has no xor_pd; the integer xor is the same bits).
__attribute__((target("avx512f"))) inline __m512d negate8(__m512d x) {
  return _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(x), _mm512_set1_epi64(INT64_MIN)));
}

template <int Order>
__attribute__((target("avx512f"))) void avx512_loop(const SnipPass& p) {
  const double* b = p.cur;
  const std::size_t k = p.k;
  const std::size_t end = p.end;
  const __m512d half = _mm512_set1_pd(0.5);
  const __m512d c4 = _mm512_set1_pd(4), c6 = _mm512_set1_pd(6), c8 = _mm512_set1_pd(8);
  const __m512d c15 = _mm512_set1_pd(15), c20 = _mm512_set1_pd(20), c28 = _mm512_set1_pd(28);
  const __m512d c56 = _mm512_set1_pd(56), c70 = _mm512_set1_pd(70);
  const std::size_t k2 = k / 2, k3 = k / 3, k23 = 2 * k / 3, k4 = k / 4, k34 = 3 * k / 4;
  std::size_t j = p.begin;
  // Scalar steps until the output is 64-byte aligned, so that the store (and the load of
  // b[j], when cur and next share an alignment) do not straddle cache lines.
  for (; j < end && reinterpret_cast<std::uintptr_t>(p.next + j) % 64 != 0; ++j) p.next[j] = clip_value<Order>(p, j);
  for (; j + 8 <= end; j += 8) {
    const __m512d outer = pair_sum8(b, j, k);
    __m512d f = _mm512_mul_pd(outer, half);
    if constexpr (Order >= 4) {
      const __m512d f4 = _mm512_div_pd(_mm512_add_pd(negate8(outer), product8(c4, pair_sum8(b, j, k2))), c6);
      f = max8(f, f4);
    }
    if constexpr (Order >= 6) {
      const __m512d f6 = _mm512_div_pd(
          _mm512_add_pd(_mm512_sub_pd(outer, product8(c6, pair_sum8(b, j, k23))), product8(c15, pair_sum8(b, j, k3))),
          c20);
      f = max8(f, f6);
    }
    if constexpr (Order >= 8) {
      const __m512d f8 =
          _mm512_div_pd(_mm512_add_pd(_mm512_sub_pd(_mm512_add_pd(negate8(outer), product8(c8, pair_sum8(b, j, k34))),
                                                    product8(c28, pair_sum8(b, j, k2))),
                                      product8(c56, pair_sum8(b, j, k4))),
                        c70);
      f = max8(f, f8);
    }
    const __m512d v = _mm512_loadu_pd(b + j);
    const __m512d keep = p.smooth ? _mm512_loadu_pd(p.smooth + j) : v;
    const __mmask8 clipped = _mm512_cmp_pd_mask(v, f, _CMP_GT_OQ);
    _mm512_storeu_pd(p.next + j, _mm512_mask_blend_pd(clipped, keep, f));
  }
  for (; j < end; ++j) p.next[j] = clip_value<Order>(p, j);
}
#endif

template <class Fn>
void by_order(int order, Fn&& fn) {
  switch (order) {
    case 4: fn.template operator()<4>(); break;
    case 6: fn.template operator()<6>(); break;
    case 8: fn.template operator()<8>(); break;
    default: fn.template operator()<2>(); break;
  }
}

}  // namespace

void snip_pass_generic(const SnipPass& p) {
  by_order(p.filter_order, [&]<int O>() { generic_loop<O>(p); });
}

void snip_pass_avx2(const SnipPass& p) {
#ifdef RAMANBENCH_SNIP_X86
  by_order(p.filter_order, [&]<int O>() { avx2_loop<O>(p); });
#else
  snip_pass_generic(p);
#endif
}

void snip_pass_avx512(const SnipPass& p) {
#ifdef RAMANBENCH_SNIP_X86
  by_order(p.filter_order, [&]<int O>() { avx512_loop<O>(p); });
#else
  snip_pass_generic(p);
#endif
}

void snip_pass(const SnipPass& p) {
#ifdef RAMANBENCH_SNIP_X86
  if (__builtin_cpu_supports("avx512f")) {
    snip_pass_avx512(p);
    return;
  }
  if (__builtin_cpu_supports("avx2")) {
    snip_pass_avx2(p);
    return;
  }
#endif
  snip_pass_generic(p);
}

}  // namespace ramanbench::spectra::detail
