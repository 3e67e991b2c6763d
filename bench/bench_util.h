// Small helpers shared by the benchmark programs.
#pragma once

#include <algorithm>
#include <vector>

namespace dpw::bench {

// Returns the median of `v` (the mean of the middle two for an even count); v not empty.
inline double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace dpw::bench
