// The difference penalty and the bandwidth-3 LDL' solve.
#include "banded_reference.hpp"

#include <algorithm>
#include <cmath>

namespace ramanbench::spectra::detail {

SymBanded::SymBanded(std::size_t n, int bandwidth)
    : n_(n), bandwidth_(bandwidth), data_(static_cast<std::size_t>(bandwidth + 1) * n, 0.0) {}

SymBanded difference_penalty(std::size_t n, int diff_order, double lam) {
  const int d = diff_order;
  SymBanded p(n, d);
  if (n <= static_cast<std::size_t>(d)) return p;
  // Row k of D holds the binomial coefficients (-1)^(d-a) C(d, a) at columns k..k+d.
  std::vector<double> c(static_cast<std::size_t>(d) + 1);
  for (int a = 0; a <= d; ++a) {
    double binom = 1;
    for (int t = 0; t < a; ++t) binom = binom * (d - t) / (t + 1);
    c[static_cast<std::size_t>(a)] = ((d - a) % 2 == 0 ? 1.0 : -1.0) * binom;
  }
  for (std::size_t k = 0; k + static_cast<std::size_t>(d) < n; ++k) {
    for (int a = 0; a <= d; ++a) {
      for (int b = 0; b <= a; ++b) {
        p.band(a - b)[k + static_cast<std::size_t>(a)] +=
            c[static_cast<std::size_t>(a)] * c[static_cast<std::size_t>(b)];
      }
    }
  }
  // Scale after summing so that entries are exactly lam * integer, as lam * (D'D) would be.
  for (int k = 0; k <= d; ++k) {
    double* band = p.band(k);
    for (std::size_t i = 0; i < n; ++i) band[i] *= lam;
  }
  return p;
}

bool factor_solve_bw3(SymBanded& a, std::span<double> b) {
  const std::size_t n = a.size();
  double* a0 = a.band(0);
  double* a1 = a.band(1);
  double* a2 = a.band(2);
  double* a3 = a.band(3);
  // Rolling state: pivots of the last three rows, multipliers of the last two rows, and the
  // forward-substituted right-hand side of the last three rows.
  double d1 = 1, d2 = 1, d3 = 1;     // D[i-1], D[i-2], D[i-3] (1: harmless before row 0)
  double m12 = 0, m13 = 0, m23 = 0;  // L[i-1][i-2], L[i-1][i-3], L[i-2][i-3]
  double y1 = 0, y2 = 0, y3 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double u3 = i >= 3 ? a3[i] : 0.0;
    const double u2 = (i >= 2 ? a2[i] : 0.0) - u3 * m23;
    const double u1 = (i >= 1 ? a1[i] : 0.0) - u3 * m13 - u2 * m12;
    const double l3 = u3 / d3, l2 = u2 / d2, l1 = u1 / d1;
    const double d = a0[i] - l3 * u3 - l2 * u2 - l1 * u1;
    if (!(d > 0) || !std::isfinite(d)) return false;
    const double yi = b[i] - l3 * y3 - l2 * y2 - l1 * y1;
    a0[i] = d;
    a1[i] = l1;
    a2[i] = l2;
    a3[i] = l3;
    b[i] = yi;
    d3 = d2;
    d2 = d1;
    d1 = d;
    m23 = m12;
    m13 = l2;
    m12 = l1;
    y3 = y2;
    y2 = y1;
    y1 = yi;
  }
  double x1 = 0, x2 = 0, x3 = 0;
  for (std::size_t i = n; i-- > 0;) {
    const double l1 = i + 1 < n ? a1[i + 1] : 0.0;
    const double l2 = i + 2 < n ? a2[i + 2] : 0.0;
    const double l3 = i + 3 < n ? a3[i + 3] : 0.0;
    const double x = b[i] / a0[i] - l1 * x1 - l2 * x2 - l3 * x3;
    b[i] = x;
    x3 = x2;
    x2 = x1;
    x1 = x;
  }
  return true;
}

}  // namespace ramanbench::spectra::detail
