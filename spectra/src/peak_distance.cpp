// The distance filter: peaks are visited from the highest down and each removes its
// neighbours closer than `distance`. Which of two equally high peaks wins depends on the
// order numpy.argsort (default kind) gives them, so that order is reproduced here exactly:
// numpy 1.24's introsort on indices (median-of-3 quicksort, partitions of at most 16 left to
// insertion sort, heapsort below a depth limit of 2*floor(log2 n)). It is not stable for more
// than 16 values, and scipy's ties follow its instability.
#include <cmath>
#include <utility>

#include "peak_detail.hpp"

namespace ramanbench::spectra::detail {
namespace {

constexpr std::ptrdiff_t insertion_limit = 16;  // partitions with <= 16 elements

}  // namespace

// Heapsort of idx[0, count) by v, 1-based heap as numpy's fallback builds it.
void numpy_heap_argsort(std::span<const double> v, std::size_t* idx, std::ptrdiff_t count) {
  std::size_t* heap = idx - 1;  // heap[1] is idx[0]
  auto sift_down = [&](std::ptrdiff_t root, std::ptrdiff_t size, std::size_t item) {
    std::ptrdiff_t hole = root;
    std::ptrdiff_t child = root * 2;
    while (child <= size) {
      if (child < size && v[heap[child]] < v[heap[child + 1]]) ++child;
      if (!(v[item] < v[heap[child]])) break;
      heap[hole] = heap[child];
      hole = child;
      child *= 2;
    }
    heap[hole] = item;
  };
  for (std::ptrdiff_t root = count / 2; root > 0; --root) sift_down(root, count, heap[root]);
  for (std::ptrdiff_t size = count; size > 1;) {
    const std::size_t item = heap[size];
    heap[size] = heap[1];
    --size;
    sift_down(1, size, item);
  }
}

namespace {

void insertion_sort(std::span<const double> v, std::size_t* lo, std::size_t* hi) {
  for (std::size_t* p = lo + 1; p <= hi; ++p) {
    const std::size_t item = *p;
    const double key = v[item];
    std::size_t* q = p;
    while (q > lo && key < v[*(q - 1)]) {
      *q = *(q - 1);
      --q;
    }
    *q = item;
  }
}

int floor_log2(std::size_t n) {
  int bits = 0;
  while (n >>= 1) ++bits;
  return bits;
}

}  // namespace

std::vector<std::size_t> numpy_argsort(std::span<const double> v) {
  std::vector<std::size_t> idx(v.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  if (idx.size() < 2) return idx;

  struct Pending {
    std::size_t* lo;
    std::size_t* hi;
    int depth;
  };
  std::vector<Pending> pending;
  std::size_t* lo = idx.data();
  std::size_t* hi = idx.data() + idx.size() - 1;
  int depth = 2 * floor_log2(idx.size());
  for (;;) {
    if (depth < 0) {
      numpy_heap_argsort(v, lo, hi - lo + 1);
    } else {
      // The depth limit is only consulted when a partition is taken up, not while the
      // smaller side keeps being split: numpy does the same.
      while (hi - lo > insertion_limit - 1) {
        std::size_t* mid = lo + ((hi - lo) >> 1);
        if (v[*mid] < v[*lo]) std::swap(*mid, *lo);
        if (v[*hi] < v[*mid]) std::swap(*hi, *mid);
        if (v[*mid] < v[*lo]) std::swap(*mid, *lo);
        const double pivot = v[*mid];
        std::size_t* left = lo;
        std::size_t* right = hi - 1;
        std::swap(*mid, *right);  // park the pivot next to the end
        for (;;) {
          do ++left;
          while (v[*left] < pivot);
          do --right;
          while (pivot < v[*right]);
          if (left >= right) break;
          std::swap(*left, *right);
        }
        std::swap(*left, *(hi - 1));
        // Defer the larger side, keep splitting the smaller one.
        --depth;
        if (left - lo < hi - left) {
          pending.push_back({left + 1, hi, depth});
          hi = left - 1;
        } else {
          pending.push_back({lo, left - 1, depth});
          lo = left + 1;
        }
      }
      insertion_sort(v, lo, hi);
    }
    if (pending.empty()) break;
    lo = pending.back().lo;
    hi = pending.back().hi;
    depth = pending.back().depth;
    pending.pop_back();
  }
  return idx;
}

std::vector<std::uint8_t> select_by_distance(std::span<const std::size_t> peaks, std::span<const double> priority,
                                             double distance) {
  const std::size_t n = peaks.size();
  std::vector<std::uint8_t> keep(n, 1);
  // Peak spacings are whole samples, so scipy rounds the distance up. Clamp before the
  // conversion: a distance beyond the signal length removes all but one peak either way.
  const double rounded = std::ceil(distance);
  const std::size_t min_spacing = rounded > 4.0e15 ? std::size_t{1} << 52 : static_cast<std::size_t>(rounded);
  const std::vector<std::size_t> order = numpy_argsort(priority);
  for (std::size_t r = n; r-- > 0;) {
    const std::size_t j = order[r];
    if (keep[j] == 0) continue;
    for (std::size_t k = j; k-- > 0 && peaks[j] - peaks[k] < min_spacing;) keep[k] = 0;
    for (std::size_t k = j + 1; k < n && peaks[k] - peaks[j] < min_spacing; ++k) keep[k] = 0;
  }
  return keep;
}

}  // namespace ramanbench::spectra::detail
