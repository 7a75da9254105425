// LAPACK-order banded Cholesky and numpy-order summation; see banded_lapack.hpp for why.
#include "banded_lapack.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "banded_penalty.hpp"

#include "fp_contract_off.hpp"  // LAPACK's rounding: no implicit FMA below

namespace ramanbench::spectra::detail {

namespace {

// dpbtf2 + dpbtrs on column storage col[k][j] = A[j + k][j] (LAPACK's AB(1 + k, j) for
// uplo = 'L'), holding the penalty; the weights are added to the diagonal here.
bool factor_solve(double* const* col, int kd, std::size_t n, const double* w, const double* y, double* z) {
  double* diag = col[0];
  for (std::size_t j = 0; j < n; ++j) diag[j] = diag[j] + w[j];
  // dpbtf2: A(j,j) = sqrt(A(j,j)); dscal the column below by 1/A(j,j); dsyr rank-1 update.
  for (std::size_t j = 0; j < n; ++j) {
    double ajj = diag[j];
    if (!(ajj > 0) || !std::isfinite(ajj)) return false;
    ajj = std::sqrt(ajj);
    diag[j] = ajj;
    const int kn = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(kd), n - 1 - j));
    if (kn == 0) continue;
    const double r = 1.0 / ajj;
    for (int k = 1; k <= kn; ++k) col[k][j] *= r;
    for (int jj = 0; jj < kn; ++jj) {
      const double xj = col[jj + 1][j];
      if (xj == 0) continue;
      const double temp = -xj;
      const std::size_t c = j + 1 + static_cast<std::size_t>(jj);
      for (int ii = jj; ii < kn; ++ii) col[ii - jj][c] += col[ii + 1][j] * temp;
    }
  }
  // dpbtrs: dtbsv('L', 'N') then dtbsv('L', 'T').
  for (std::size_t i = 0; i < n; ++i) z[i] = w[i] * y[i];
  for (std::size_t j = 0; j < n; ++j) {
    if (z[j] == 0) continue;
    z[j] /= diag[j];
    const double t = z[j];
    for (int k = 1; k <= kd && j + static_cast<std::size_t>(k) < n; ++k)
      z[j + static_cast<std::size_t>(k)] -= t * col[k][j];
  }
  for (std::size_t j = n; j-- > 0;) {
    double t = z[j];
    const int kmax = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(kd), n - 1 - j));
    for (int k = kmax; k >= 1; --k) t -= col[k][j] * z[j + static_cast<std::size_t>(k)];
    z[j] = t / diag[j];
  }
  return true;
}

}  // namespace

bool lapack_cholesky_smooth(const SymBanded& penalty, std::span<const double> w, std::span<const double> y,
                            std::span<double> z, SymBanded& scratch) {
  const std::size_t n = penalty.size();
  const int kd = penalty.bandwidth();
  if (scratch.size() != n || scratch.bandwidth() != kd) scratch = SymBanded(n, kd);
  std::array<double*, max_diff_order + 1> col{};
  if (kd > max_diff_order) return false;
  for (int k = 0; k <= kd; ++k) {
    const double* src = penalty.band(k);
    double* dst = scratch.band(k);
    const auto ku = static_cast<std::size_t>(k);
    for (std::size_t j = 0; j + ku < n; ++j) dst[j] = src[j + ku];
    for (std::size_t j = n - std::min(n, ku); j < n; ++j) dst[j] = 0;
    col[static_cast<std::size_t>(k)] = dst;
  }
  return factor_solve(col.data(), kd, n, w.data(), y.data(), z.data());
}

// L' z = t by back substitution, z_j = (t_j - x1_j z_{j+1} - x2_j z_{j+2}) r_j, split into
// eight segments that run interleaved (eight independent dependency chains): each segment
// solves from a zero state below it (into z) and for the two unit states (into h1, h2); a
// short upward sweep fixes the true states, and one pass adds them in. `z` holds t on entry.
void back_substitute(const double* x1, const double* x2, const double* r, double* z, double* h1, double* h2,
                     std::size_t n) {
  constexpr std::size_t K = 8;
  const std::size_t seg = (n + K - 1) / K;
  if (n < 16 * K) {
    double z1 = 0, z2 = 0;
    for (std::size_t j = n; j-- > 0;) {
      const double v = (z[j] - x1[j] * z1 - x2[j] * z2) * r[j];
      z[j] = v;
      z2 = z1;
      z1 = v;
    }
    return;
  }
  double p1[K] = {}, p2[K] = {}, a1[K] = {}, a2[K] = {}, b1[K] = {}, b2[K] = {};
  for (std::size_t k = 0; k < K; ++k) {
    a1[k] = 1;  // h1: z just below the segment = 1, the next one 0
    b2[k] = 1;  // h2: the other way round
  }
  for (std::size_t i = seg; i-- > 0;) {
#pragma GCC unroll 8
    for (std::size_t k = 0; k < K; ++k) {
      const std::size_t j = k * seg + i;
      if (j >= n) continue;  // the last segment is shorter
      const double u1 = x1[j], u2 = x2[j], rj = r[j];
      const double p = (z[j] - u1 * p1[k] - u2 * p2[k]) * rj;
      const double a = (0 - u1 * a1[k] - u2 * a2[k]) * rj;
      const double b = (0 - u1 * b1[k] - u2 * b2[k]) * rj;
      z[j] = p;
      h1[j] = a;
      h2[j] = b;
      p2[k] = p1[k];
      p1[k] = p;
      a2[k] = a1[k];
      a1[k] = a;
      b2[k] = b1[k];
      b1[k] = b;
    }
  }
  // From the bottom segment up: the true z below segment k are the top two rows of k + 1.
  double below0[K] = {}, below1[K] = {};
  for (std::size_t k = K - 1; k-- > 0;) {
    const std::size_t t0 = (k + 1) * seg, t1 = t0 + 1;
    below0[k] = z[t0] + h1[t0] * below0[k + 1] + h2[t0] * below1[k + 1];
    below1[k] = z[t1] + h1[t1] * below0[k + 1] + h2[t1] * below1[k + 1];
  }
  for (std::size_t k = 0; k + 1 < K; ++k) {
    const std::size_t end = std::min(n, (k + 1) * seg);
    for (std::size_t j = k * seg; j < end; ++j) z[j] += h1[j] * below0[k] + h2[j] * below1[k];
  }
}

// The LAPACK-order factorization specialised to kd = 2 and streamed through registers:
// A(j,j) = sqrt(...), the column scaled by 1/A(j,j), the rank-1 update, in LAPACK's order and
// roundings (the tests compare it bit for bit with the generic loops). Only this factor must
// match LAPACK's bits: the solve's sensitivity to rounding lives in it, and the two
// triangular solves done any accurate way agree with LAPACK's to ~1e-12 of the data range,
// so they multiply by 1/A(j,j) and the backward one runs in interleaved segments.
bool lapack_penta_smooth(double lam, std::span<const double> w, std::span<const double> y, std::span<double> z,
                         std::span<double> scratch) {
  const std::size_t n = y.size();
  const SecondDifferencePenalty pen{lam, n};
  const std::size_t stride = scratch.size() / 5;  // callers pad it (banded_arena.hpp)
  double* rinv = scratch.data();
  double* c1 = rinv + stride;
  double* c2 = c1 + stride;
  double* h1 = c2 + stride;
  double* h2 = h1 + stride;
  auto sub1 = [&](std::size_t r) { return r < n ? pen.sub1(r) : 0.0; };
  auto sub2 = [&](std::size_t r) { return r < n ? pen.sub2(r) : 0.0; };
  // Pending col0 of rows j and j+1, col1 of row j, right-hand side of rows j and j+1.
  double d0 = pen.diag(0) + w[0], d1 = n > 1 ? pen.diag(1) + w[1] : 0.0, e0 = sub1(1);
  double f0 = w[0] * y[0], f1 = n > 1 ? w[1] * y[1] : 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    if (!(d0 > 0) || !std::isfinite(d0)) return false;
    const double ajj = std::sqrt(d0);
    const double r = 1.0 / ajj;
    const double x1 = e0 * r;
    const double x2 = sub2(j + 2) * r;
    const double nd0 = d1 - x1 * x1;
    const double ne0 = sub1(j + 2) - x2 * x1;
    double nd1 = 0, nf1 = 0;
    if (j + 2 < n) {
      nd1 = (pen.diag(j + 2) + w[j + 2]) - x2 * x2;
      nf1 = w[j + 2] * y[j + 2];
    }
    const double t = f0 * r;
    rinv[j] = r;
    c1[j] = x1;
    c2[j] = x2;
    z[j] = t;
    d0 = nd0;
    d1 = nd1;
    e0 = ne0;
    f0 = f1 - t * x1;
    f1 = nf1 - t * x2;
  }
  back_substitute(c1, c2, rinv, z.data(), h1, h2, n);
  return true;
}

// numpy/core/src/umath/loops_utils.h pairwise_sum, described: below 8 elements a plain loop;
// up to 128, eight interleaved partial sums combined as ((0+1)+(2+3))+((4+5)+(6+7)) plus a
// plain loop over the remainder; above, split at half rounded down to a multiple of 8.
double numpy_sum(std::span<const double> x) {
  const std::size_t n = x.size();
  if (n < 8) {
    double s = 0.0;
    for (double v : x) s += v;
    return s;
  }
  if (n <= 128) {
    double r[8];
    for (int k = 0; k < 8; ++k) r[k] = x[static_cast<std::size_t>(k)];
    std::size_t i = 8;
    for (; i < n - (n % 8); i += 8) {
      for (std::size_t k = 0; k < 8; ++k) r[k] += x[i + k];
    }
    double s = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) s += x[i];
    return s;
  }
  std::size_t half = n / 2;
  half -= half % 8;
  return numpy_sum(x.first(half)) + numpy_sum(x.subspan(half));
}

}  // namespace ramanbench::spectra::detail
