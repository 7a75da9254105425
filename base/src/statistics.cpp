// Order statistics (statistics.hpp).
#include "ramanbench/base/statistics.hpp"

#include <algorithm>

namespace ramanbench::base {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  const double hi = *mid;
  if (v.size() % 2 == 1) return hi;
  return 0.5 * (*std::max_element(v.begin(), mid) + hi);
}

}  // namespace ramanbench::base
