// Weight-update kernel templates of the Whittaker baselines (residual statistics, asls,
// logistic arpls/aspls and airpls weights) plus the polynomial core of the vector exp.
// Same inclusion rules as banded_lanes_impl.hpp: only from a banded_isa_*.cpp, after its
// standard headers and inside its target region.
//
// Each kernel walks the rows in pairs with two sets of partial sums, which halves the add
// chains; the per-element work is an always-inline step so the accumulators stay registers.
#pragma once

#include "banded_kernels.hpp"

#define RAMANBENCH_INLINE inline __attribute__((always_inline))

namespace ramanbench::spectra::detail {
namespace {

// e^r for |r| <= ln2 / 2 by its Taylor series to degree 13 (Horner): the first omitted term is
// below 4e-18, so the result is within an ulp or two after rounding.
template <class V>
RAMANBENCH_INLINE typename V::reg exp_reduced(typename V::reg r) {
  typename V::reg p = V::set1(1.0 / 6227020800.0);
  p = V::fmadd(p, r, V::set1(1.0 / 479001600.0));
  p = V::fmadd(p, r, V::set1(1.0 / 39916800.0));
  p = V::fmadd(p, r, V::set1(1.0 / 3628800.0));
  p = V::fmadd(p, r, V::set1(1.0 / 362880.0));
  p = V::fmadd(p, r, V::set1(1.0 / 40320.0));
  p = V::fmadd(p, r, V::set1(1.0 / 5040.0));
  p = V::fmadd(p, r, V::set1(1.0 / 720.0));
  p = V::fmadd(p, r, V::set1(1.0 / 120.0));
  p = V::fmadd(p, r, V::set1(1.0 / 24.0));
  p = V::fmadd(p, r, V::set1(1.0 / 6.0));
  p = V::fmadd(p, r, V::set1(0.5));
  p = V::fmadd(p, r, V::set1(1.0));
  return V::fmadd(p, r, V::set1(1.0));
}

template <class V>
struct StatSums {
  typename V::reg count, sum_neg, sum_sq, sum_all;
};

// Negative residuals relative to `shift`: count, sum of (r - shift), sum of (r - shift)^2;
// plus the plain sum of all residuals.
template <class V>
RAMANBENCH_INLINE void stat_step(const double* y, const double* z, std::size_t at, typename V::reg shift,
                                 StatSums<V>& s) {
  using R = typename V::reg;
  const R zero = V::zero();
  const R res = V::sub(V::load(y + at), V::load(z + at));
  const auto neg = V::lt(res, zero);
  const R dev = V::select(neg, zero, V::sub(res, shift));
  s.count = V::add(s.count, V::select(neg, zero, V::set1(1.0)));
  s.sum_neg = V::add(s.sum_neg, dev);
  s.sum_sq = V::fmadd(dev, dev, s.sum_sq);
  s.sum_all = V::add(s.sum_all, res);
}

template <class V>
void stats_columns(const double* y, const double* z, std::size_t rows, std::size_t lanes, const double* shift,
                   double* count, double* sum_neg, double* sum_sq, double* sum_all) {
  using R = typename V::reg;
  constexpr std::size_t W = V::width;
  for (std::size_t c = 0; c < lanes; c += W) {
    const R sh = shift != nullptr ? V::load(shift + c) : V::zero();
    StatSums<V> a{V::zero(), V::zero(), V::zero(), V::zero()}, b = a;
    std::size_t r = 0;
    for (; r + 1 < rows; r += 2) {
      stat_step<V>(y, z, r * lanes + c, sh, a);
      stat_step<V>(y, z, (r + 1) * lanes + c, sh, b);
    }
    if (r < rows) stat_step<V>(y, z, r * lanes + c, sh, a);
    V::store(count + c, V::add(a.count, b.count));
    V::store(sum_neg + c, V::add(a.sum_neg, b.sum_neg));
    if (sum_sq != nullptr) V::store(sum_sq + c, V::add(a.sum_sq, b.sum_sq));
    V::store(sum_all + c, V::add(a.sum_all, b.sum_all));
  }
}

template <class V>
void neg_stats(const double* y, const double* z, std::size_t rows, std::size_t lanes, double* count, double* sum_neg,
               double* sum_all) {
  stats_columns<V>(y, z, rows, lanes, nullptr, count, sum_neg, nullptr, sum_all);
}

template <class V>
void neg_moments(const double* y, const double* z, std::size_t rows, std::size_t lanes, const double* shift,
                 double* count, double* sum_dev, double* sum_sq, double* sum_all) {
  stats_columns<V>(y, z, rows, lanes, shift, count, sum_dev, sum_sq, sum_all);
}

template <class V>
struct DiffSums {
  typename V::reg diff_sq, old_sq;
};

template <class V>
RAMANBENCH_INLINE void diff_step(typename V::reg old, typename V::reg nw, DiffSums<V>& s) {
  const typename V::reg dif = V::sub(nw, old);
  s.diff_sq = V::fmadd(dif, dif, s.diff_sq);
  s.old_sq = V::fmadd(old, old, s.old_sq);
}

// Shared row walk of the weight kernels: Step(at, sums) computes and stores one register of
// new weights and adds to the sums.
template <class V, class Step>
RAMANBENCH_INLINE void weight_columns(std::size_t rows, std::size_t lanes, std::size_t c, double* diff_sq,
                                      double* old_sq, const Step& step) {
  DiffSums<V> a{V::zero(), V::zero()}, b = a;
  std::size_t r = 0;
  for (; r + 1 < rows; r += 2) {
    step(r * lanes + c, a);
    step((r + 1) * lanes + c, b);
  }
  if (r < rows) step(r * lanes + c, a);
  V::store(diff_sq + c, V::add(a.diff_sq, b.diff_sq));
  V::store(old_sq + c, V::add(a.old_sq, b.old_sq));
}

// What every weight step reads and writes: data, baseline, the weights and the new weights.
// keep() adds one register's change to the sums and stores the new weights.
template <class V>
struct WeightRows {
  const double *y, *z, *w;
  double* w_new;
  RAMANBENCH_INLINE void keep(std::size_t at, typename V::reg old, typename V::reg nw, DiffSums<V>& s) const {
    diff_step<V>(old, nw, s);
    V::store(w_new + at, nw);
  }
};

template <class V>
struct AslsStep {
  WeightRows<V> io;
  typename V::reg above, below;
  RAMANBENCH_INLINE void operator()(std::size_t at, DiffSums<V>& s) const {
    const typename V::reg old = V::load(io.w + at);
    // y > z, not y - z > 0: the same for finite values, and literally pybaselines' test.
    const typename V::reg nw = V::select(V::lt(V::load(io.z + at), V::load(io.y + at)), below, above);
    io.keep(at, old, nw, s);
  }
};

template <class V>
void weights_asls(const double* y, const double* z, const double* w, double* w_new, std::size_t rows, std::size_t lanes,
                  double p, double* diff_sq, double* old_sq) {
  const AslsStep<V> step{{y, z, w, w_new}, V::set1(p), V::set1(1.0 - p)};
  for (std::size_t c = 0; c < lanes; c += V::width) weight_columns<V>(rows, lanes, c, diff_sq, old_sq, step);
}

template <class V>
struct LogisticStep {
  WeightRows<V> io;
  typename V::reg off, scale;
  RAMANBENCH_INLINE void operator()(std::size_t at, DiffSums<V>& s) const {
    using R = typename V::reg;
    const R old = V::load(io.w + at);
    const R res = V::sub(V::load(io.y + at), V::load(io.z + at));
    // exp(700) keeps 1 + e finite, so a reciprocal estimate stays valid; the weight is then
    // 1e-304 instead of 0, which no solve can tell apart.
    const R t = V::min(V::mul(scale, V::sub(res, off)), V::set1(700.0));
    const R nw = V::recip(V::add(V::set1(1.0), V::exp(t)));
    io.keep(at, old, nw, s);
  }
};

template <class V>
void weights_logistic(const double* y, const double* z, const double* w, double* w_new, std::size_t rows,
                      std::size_t lanes, const double* offset, const double* scale, double* diff_sq, double* old_sq) {
  for (std::size_t c = 0; c < lanes; c += V::width) {
    const LogisticStep<V> step{{y, z, w, w_new}, V::load(offset + c), V::load(scale + c)};
    weight_columns<V>(rows, lanes, c, diff_sq, old_sq, step);
  }
}

template <class V>
struct AirplsStep {
  WeightRows<V> io;
  typename V::reg scale;
  RAMANBENCH_INLINE void operator()(std::size_t at, DiffSums<V>& s) const {
    using R = typename V::reg;
    const R zero = V::zero();
    const R old = V::load(io.w + at);
    const R res = V::sub(V::load(io.y + at), V::load(io.z + at));
    // pybaselines clips the exponent at log(DBL_MAX); it never gets near with min(i, 50).
    const R arg = V::min(V::sub(zero, V::mul(scale, res)), V::set1(709.782712893384));
    const R nw = V::select(V::lt(res, zero), zero, V::exp(arg));
    io.keep(at, old, nw, s);
  }
};

template <class V>
void weights_airpls(const double* y, const double* z, const double* w, double* w_new, std::size_t rows,
                    std::size_t lanes, const double* scale, double* diff_sq, double* old_sq) {
  for (std::size_t c = 0; c < lanes; c += V::width) {
    const AirplsStep<V> step{{y, z, w, w_new}, V::load(scale + c)};
    weight_columns<V>(rows, lanes, c, diff_sq, old_sq, step);
  }
}

}  // namespace
}  // namespace ramanbench::spectra::detail
