// Order statistics shared by the processing stages.
#pragma once

#include <vector>

namespace ramanbench::base {

// The median (the mean of the two middle values for an even count); 0 for no values.
// Takes a copy because it reorders it.
double median(std::vector<double> v);

}  // namespace ramanbench::base
