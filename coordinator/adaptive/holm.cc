#include "coordinator/adaptive/holm.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace dpw::adaptive {

std::vector<double> HolmAdjust(const std::vector<double>& p) {
  const size_t m = p.size();
  std::vector<size_t> order(m);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return p[x] < p[y]; });
  std::vector<double> adjusted(m);
  double running = 0.0;  // the max over the smaller p-values: adjusted values never decrease
  for (size_t j = 0; j < m; ++j) {
    const double scaled = static_cast<double>(m - j) * p[order[j]];
    running = std::fmin(1.0, std::fmax(running, scaled));
    adjusted[order[j]] = running;
  }
  return adjusted;
}

}  // namespace dpw::adaptive
