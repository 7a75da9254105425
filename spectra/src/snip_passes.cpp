// The sequence of SNIP clipping passes: one pass per window size over the whole padded
// array, or (increasing windows, no smoothing) all passes pipelined in one sweep.
#include <algorithm>
#include <cstring>
#include <vector>

#include "snip_kernels.hpp"

namespace ramanbench::spectra::detail {

namespace {

// scipy.ndimage.uniform_filter1d(v, 2*s+1, mode='reflect') into `out`. Like scipy it keeps
// a running window sum and divides each output by the width: the same rounding, so the
// clip-or-smooth decisions of the next pass are the same as pybaselines'.
void moving_mean_reflect(const double* v, std::size_t m_size, std::size_t s, double* out) {
  const auto m = static_cast<std::ptrdiff_t>(m_size);
  const auto at = [&](std::ptrdiff_t i) {
    if (i < 0) return v[-i - 1];
    if (i >= m) return v[2 * m - i - 1];
    return v[i];
  };
  const auto half = static_cast<std::ptrdiff_t>(s);
  const double size = static_cast<double>(2 * s + 1);
  double sum = 0;
  for (std::ptrdiff_t i = -half; i <= half; ++i) sum += at(i);
  out[0] = sum / size;
  // Reflection is only needed near the ends; the middle reads v directly.
  const std::ptrdiff_t mid_begin = std::min(m, half + 1), mid_end = std::max(mid_begin, m - half);
  std::ptrdiff_t j = 1;
  for (; j < mid_begin; ++j) {
    sum += at(j + half) - at(j - half - 1);
    out[j] = sum / size;
  }
  for (; j < mid_end; ++j) {
    sum += v[j + half] - v[j - half - 1];
    out[j] = sum / size;
  }
  for (; j < m; ++j) {
    sum += at(j + half) - at(j - half - 1);
    out[j] = sum / size;
  }
}

void copy(const double* from, double* to, std::size_t first, std::size_t count) {
  if (count > 0) std::memcpy(to + first, from + first, count * sizeof(double));
}

}  // namespace

double* snip_passes_per_window(double* a, double* b, double* smooth, std::size_t m, int half_window, bool decreasing,
                               std::size_t smooth_half_window, int filter_order) {
  double* cur = a;
  double* next = b;
  SnipPass pass;
  pass.m = m;
  pass.filter_order = filter_order;
  for (int step = 0; step < half_window; ++step) {
    const auto k = static_cast<std::size_t>(decreasing ? half_window - step : step + 1);
    if (smooth_half_window > 0) moving_mean_reflect(cur, m, smooth_half_window, smooth);
    pass.cur = cur;
    pass.next = next;
    pass.smooth = smooth_half_window > 0 ? smooth : nullptr;
    pass.k = k;
    pass.begin = k;
    pass.end = m - k;
    snip_pass(pass);
    // Points outside [k, m-k) keep their value.
    copy(cur, next, 0, k);
    copy(cur, next, m - k, k);
    std::swap(cur, next);
  }
  return cur;
}

double* snip_passes_pipelined(double* a, double* b, std::size_t m, int half_window, int filter_order,
                              std::size_t chunk) {
  if (half_window < 1) return a;
  const auto passes = static_cast<std::size_t>(half_window);
  double* buf[2] = {a, b};  // pass p reads buf[(p-1)%2] and writes buf[p%2]; pass 0 is the input
  // frontier[p]: pass p has computed [p, frontier[p]); frontier[0] = m (the input is complete).
  std::vector<std::size_t> frontier(passes + 1, 0);
  std::vector<char> started(passes + 1, 0), finished(passes + 1, 0);
  frontier[0] = m;
  finished[0] = 1;
  SnipPass pass;
  pass.m = m;
  pass.filter_order = filter_order;
  while (!finished[passes]) {
    for (std::size_t p = 1; p <= passes; ++p) {
      if (finished[p]) continue;
      const std::size_t k = p;
      const std::size_t available = finished[p - 1] ? m : frontier[p - 1];
      // Position j needs pass p-1 at j + k.
      const std::size_t limit = available > k ? std::min(available - k, m - k) : 0;
      if (!started[p]) {
        if (limit <= k) break;                     // neither this pass nor any later one can move yet
        copy(buf[(p - 1) % 2], buf[p % 2], 0, k);  // left edge keeps pass p-1's values
        started[p] = 1;
        frontier[p] = k;
      }
      const std::size_t target = std::min(limit, frontier[p] + chunk);
      if (target > frontier[p]) {
        pass.cur = buf[(p - 1) % 2];
        pass.next = buf[p % 2];
        pass.k = k;
        pass.begin = frontier[p];
        pass.end = target;
        snip_pass(pass);
        frontier[p] = target;
      }
      if (frontier[p] == m - k) {
        copy(buf[(p - 1) % 2], buf[p % 2], m - k, k);  // right edge, final once pass p-1 is
        finished[p] = 1;
      }
    }
  }
  return buf[passes % 2];
}

}  // namespace ramanbench::spectra::detail
