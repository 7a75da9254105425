// Solver kernel templates, instantiated once per instruction set. Include this only from a
// banded_isa_*.cpp file, after its standard headers and inside its target region: everything
// here has internal linkage so that each instruction set gets its own copy (no ODR mixing).
//
// V is a register policy (width, reg, load, store, set1, add, mul, fmadd = a*b+c,
// fnmadd = c-a*b, recip); G registers are interleaved per row so that G * V::width
// independent recurrences are in flight, which hides the latency of the division chain.
#pragma once

#include "banded_kernels.hpp"

namespace ramanbench::spectra::detail {
namespace {

// One lane register's LDL' recurrence (rows r-1 and r-2 carried): each row gives l1 =
// L[r][r-1], l2 = L[r][r-2], 1/d and the forward value f. The chain per row is d -> 1/d ->
// l1 -> d, everything else hangs off it.
template <class V>
struct PentaRecurrence {
  using R = typename V::reg;
  R invd1, invd2, l1p, f1, f2;  // rows r-1 and r-2
  R l1, l2, id, fv;             // the row just eliminated

  // Before row 0: invd[-1] = invd[-2] = 0, l1[-1] = 0, f[-1] = f[-2] = 0.
  __attribute__((always_inline)) void reset() { invd1 = invd2 = l1p = f1 = f2 = l1 = l2 = id = fv = V::zero(); }

  // Row with weight wv, data yv and penalty row (c = sub2, b = sub1, dd = diag).
  __attribute__((always_inline)) void eliminate(R wv, R yv, R c, R b, R dd) {
    const R rhs = V::mul(wv, yv);
    const R a = V::add(wv, dd);
    l2 = V::mul(c, invd2);
    const R u = V::fnmadd(c, l1p, b);  // b - c * l1[r-1] = l1[r] * d[r-1]
    // d = a - l2 c - u^2 / d[r-1]: only one FMA between 1/d[r-1] and 1/d.
    const R d = V::fnmadd(V::mul(u, u), invd1, V::fnmadd(l2, c, a));
    l1 = V::mul(u, invd1);
    id = V::recip(d);
    fv = V::fnmadd(l1, f1, V::fnmadd(l2, f2, rhs));
    invd2 = invd1;
    invd1 = id;
    l1p = l1;
    f2 = f1;
    f1 = fv;
  }
  __attribute__((always_inline)) void store(std::size_t at, double* l1o, double* invdo, double* fo) const {
    V::store(l1o + at, l1);
    V::store(invdo + at, id);
    V::store(fo + at, fv);
  }
};

// Batch forward pass: A = L D L', L unit lower with l1 = L[r][r-1], l2 = L[r][r-2] =
// sub2[r] * invd[r-2]. Starting from invd[-1] = invd[-2] = 0 and l1[-1] = 0 needs no special
// first rows.
template <class V, int G>
void batch_forward(const double* w, const double* y, PenaltyRows pen, std::size_t rows, double* l1o, double* invdo,
                   double* fo) {
  using R = typename V::reg;
  constexpr std::size_t W = V::width;
  constexpr std::size_t L = W * G;
  PentaRecurrence<V> lane[G];
  RAMANBENCH_UNROLL_LANES
  for (int g = 0; g < G; ++g) lane[g].reset();
  for (std::size_t r = 0; r < rows; ++r) {
    const R c = V::set1(pen.sub2[r]);
    const R b = V::set1(pen.sub1[r]);
    const R dd = V::set1(pen.diag[r]);
    RAMANBENCH_UNROLL_LANES
    for (int g = 0; g < G; ++g) {
      const std::size_t at = r * L + static_cast<std::size_t>(g) * W;
      lane[g].eliminate(V::load(w + at), V::load(y + at), c, b, dd);
      lane[g].store(at, l1o, invdo, fo);
    }
  }
}

// x[r] = invd[r] * (f[r] - sub2[r+2] * x[r+2]) - l1[r+1] * x[r+1]  (l2[r+2] = sub2[r+2] * invd[r]).
template <class V, int G>
void batch_backward(const double* l1i, const double* invdi, const double* fi, const double* sub2, std::size_t rows,
                    double* z) {
  using R = typename V::reg;
  constexpr std::size_t W = V::width;
  constexpr std::size_t L = W * G;
  R x1[G], x2[G], l1n[G];
  RAMANBENCH_UNROLL_LANES
  for (int g = 0; g < G; ++g) x1[g] = x2[g] = l1n[g] = V::zero();
  for (std::size_t r = rows; r-- > 0;) {
    const R c2 = V::set1(r + 2 < rows ? sub2[r + 2] : 0.0);
    RAMANBENCH_UNROLL_LANES
    for (int g = 0; g < G; ++g) {
      const std::size_t at = r * L + static_cast<std::size_t>(g) * W;
      const R t = V::mul(V::load(invdi + at), V::fnmadd(c2, x2[g], V::load(fi + at)));
      const R x = V::fnmadd(l1n[g], x1[g], t);
      V::store(z + at, x);
      x2[g] = x1[g];
      x1[g] = x;
      l1n[g] = V::load(l1i + at);
    }
  }
}

// Partitioned solver, interior forward pass. Besides the rhs it substitutes the two coupling
// columns to the separator above the block: A[I0][s0] = sub2, A[I0][s1] = sub1, A[I1][s1] = sub2.
template <class V, int G>
void interior_forward(const double* w, const double* y, InteriorPenalty pen, std::size_t rows, double* l1o,
                      double* invdo, double* fo, double* fl0o, double* fl1o) {
  using R = typename V::reg;
  constexpr std::size_t W = V::width;
  constexpr std::size_t L = W * G;
  const R c = V::set1(pen.sub2);
  const R b = V::set1(pen.sub1);
  const R dd = V::set1(pen.diag);
  const R zero = V::zero();
  PentaRecurrence<V> lane[G];
  R p1[G], p2[G], q1[G], q2[G];
  RAMANBENCH_UNROLL_LANES
  for (int g = 0; g < G; ++g) {
    lane[g].reset();
    p1[g] = p2[g] = q1[g] = q2[g] = V::zero();
  }
  for (std::size_t r = 0; r < rows; ++r) {
    // The coupling columns are non-zero only in the first two rows.
    const R e0 = r == 0 ? c : zero;
    const R e1 = r == 0 ? b : (r == 1 ? c : zero);
    RAMANBENCH_UNROLL_LANES
    for (int g = 0; g < G; ++g) {
      const std::size_t at = r * L + static_cast<std::size_t>(g) * W;
      auto& e = lane[g];
      e.eliminate(V::load(w + at), V::load(y + at), c, b, dd);
      const R pv = V::fnmadd(e.l1, p1[g], V::fnmadd(e.l2, p2[g], e0));
      const R qv = V::fnmadd(e.l1, q1[g], V::fnmadd(e.l2, q2[g], e1));
      e.store(at, l1o, invdo, fo);
      V::store(fl0o + at, pv);
      V::store(fl1o + at, qv);
      p2[g] = p1[g];
      p1[g] = pv;
      q2[g] = q1[g];
      q1[g] = qv;
    }
  }
}

// Interior backward sweep over five columns (g from f, ZL0/ZL1 from fl0/fl1, ZR0/ZR1 from the
// couplings to the separator below), storing nothing but their tips: the reduced system
// needs only rows 0, 1 and n-2, n-1, and interior_solve recomputes the block afterwards, which
// moves half the memory traffic of storing all five columns. The couplings below,
// A[I(n-2)][s0] = sub2, A[I(n-1)][s0] = sub1, A[I(n-1)][s1] = sub2, after forward substitution
// are (sub2, sub1 - l1[n-1] sub2) and (0, sub2) in the last two rows.
// tips[k * lanes + lane]: k = 0..9 top rows 0, 1 of g, ZL0, ZL1, ZR0, ZR1; k = 10..14 g, ZR0
// at rows n-2, n-1 and ZR1 at row n-1.
template <class V, int G>
void interior_tips(const double* l1i, const double* invdi, const double* f, const double* fl0, const double* fl1,
                   InteriorPenalty pen, std::size_t rows, double* tips) {
  using R = typename V::reg;
  constexpr std::size_t W = V::width;
  constexpr std::size_t L = W * G;
  const R c = V::set1(pen.sub2);
  const R b = V::set1(pen.sub1);
  const R zero = V::zero();
  R g1[G], g2[G], a1[G], a2[G], b1[G], b2[G], s1[G], s2[G], t1[G], t2[G], l1n[G];
  RAMANBENCH_UNROLL_LANES
  for (int g = 0; g < G; ++g) {
    g1[g] = g2[g] = a1[g] = a2[g] = b1[g] = b2[g] = V::zero();
    s1[g] = s2[g] = t1[g] = t2[g] = l1n[g] = V::zero();
  }
  for (std::size_t r = rows; r-- > 0;) {
    RAMANBENCH_UNROLL_LANES
    for (int g = 0; g < G; ++g) {
      const std::size_t at = r * L + static_cast<std::size_t>(g) * W;
      const R id = V::load(invdi + at);
      R e0 = zero;
      R e1 = zero;
      if (r + 1 == rows) {
        e0 = V::fnmadd(V::load(l1i + at), c, b);
        e1 = c;
      } else if (r + 2 == rows) {
        e0 = c;
      }
      const R gv = V::fnmadd(l1n[g], g1[g], V::mul(id, V::fnmadd(c, g2[g], V::load(f + at))));
      const R av = V::fnmadd(l1n[g], a1[g], V::mul(id, V::fnmadd(c, a2[g], V::load(fl0 + at))));
      const R bv = V::fnmadd(l1n[g], b1[g], V::mul(id, V::fnmadd(c, b2[g], V::load(fl1 + at))));
      const R sv = V::fnmadd(l1n[g], s1[g], V::mul(id, V::fnmadd(c, s2[g], e0)));
      const R tv = V::fnmadd(l1n[g], t1[g], V::mul(id, V::fnmadd(c, t2[g], e1)));
      g2[g] = g1[g];
      g1[g] = gv;
      a2[g] = a1[g];
      a1[g] = av;
      b2[g] = b1[g];
      b1[g] = bv;
      s2[g] = s1[g];
      s1[g] = sv;
      t2[g] = t1[g];
      t1[g] = tv;
      l1n[g] = V::load(l1i + at);
      const std::size_t lane = static_cast<std::size_t>(g) * W;
      if (r + 1 == rows) {
        V::store(tips + 11 * L + lane, gv);
        V::store(tips + 13 * L + lane, sv);
        V::store(tips + 14 * L + lane, tv);
      } else if (r + 2 == rows) {
        V::store(tips + 10 * L + lane, gv);
        V::store(tips + 12 * L + lane, sv);
      }
    }
  }
  // After the sweep, the "1" registers hold row 0 and the "2" registers row 1.
  RAMANBENCH_UNROLL_LANES
  for (int g = 0; g < G; ++g) {
    const std::size_t lane = static_cast<std::size_t>(g) * W;
    V::store(tips + 0 * L + lane, g1[g]);
    V::store(tips + 1 * L + lane, g2[g]);
    V::store(tips + 2 * L + lane, a1[g]);
    V::store(tips + 3 * L + lane, a2[g]);
    V::store(tips + 4 * L + lane, b1[g]);
    V::store(tips + 5 * L + lane, b2[g]);
    V::store(tips + 6 * L + lane, s1[g]);
    V::store(tips + 7 * L + lane, s2[g]);
    V::store(tips + 8 * L + lane, t1[g]);
    V::store(tips + 9 * L + lane, t2[g]);
  }
}

// The interior solution once the separators are known: back substitution of
// f - fl0 x_above0 - fl1 x_above1 - (forward-substituted couplings below) x_below, with four
// per-lane coefficients coef[k * lanes + lane] = x_above0, x_above1, x_below0, x_below1.
template <class V, int G>
void interior_solve(const double* l1i, const double* invdi, const double* f, const double* fl0, const double* fl1,
                    InteriorPenalty pen, const double* coef, std::size_t rows, double* z) {
  using R = typename V::reg;
  constexpr std::size_t W = V::width;
  constexpr std::size_t L = W * G;
  const R c = V::set1(pen.sub2);
  const R b = V::set1(pen.sub1);
  R k0[G], k1[G], k2[G], k3[G], x1[G], x2[G], l1n[G];
  RAMANBENCH_UNROLL_LANES
  for (int g = 0; g < G; ++g) {
    const std::size_t lane = static_cast<std::size_t>(g) * W;
    k0[g] = V::load(coef + lane);
    k1[g] = V::load(coef + L + lane);
    k2[g] = V::load(coef + 2 * L + lane);
    k3[g] = V::load(coef + 3 * L + lane);
    x1[g] = x2[g] = l1n[g] = V::zero();
  }
  for (std::size_t r = rows; r-- > 0;) {
    RAMANBENCH_UNROLL_LANES
    for (int g = 0; g < G; ++g) {
      const std::size_t at = r * L + static_cast<std::size_t>(g) * W;
      R rhs = V::fnmadd(k1[g], V::load(fl1 + at), V::fnmadd(k0[g], V::load(fl0 + at), V::load(f + at)));
      if (r + 1 == rows) {
        rhs = V::fnmadd(k2[g], V::fnmadd(V::load(l1i + at), c, b), rhs);
        rhs = V::fnmadd(k3[g], c, rhs);
      } else if (r + 2 == rows) {
        rhs = V::fnmadd(k2[g], c, rhs);
      }
      const R x = V::fnmadd(l1n[g], x1[g], V::mul(V::load(invdi + at), V::fnmadd(c, x2[g], rhs)));
      V::store(z + at, x);
      x2[g] = x1[g];
      x1[g] = x;
      l1n[g] = V::load(l1i + at);
    }
  }
}

}  // namespace
}  // namespace ramanbench::spectra::detail
