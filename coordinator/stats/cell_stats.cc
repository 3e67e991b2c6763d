#include "coordinator/stats/cell_stats.h"

#include <cmath>

namespace dpw::stats {

double OnePassStddev(const OnePassSums& s) {
  if (s.n <= 1 || s.min == s.max) return 0.0;
  const double n = static_cast<double>(s.n);
  return std::sqrt(std::max(0.0, (s.sum2 - s.sum * s.sum / n) / (n - 1)));
}

double Ci95HalfWidth(int64_t n, double stddev, T95Cache& t95) {
  if (n <= 1) return 0.0;
  return t95(n - 1) * stddev / std::sqrt(static_cast<double>(n));
}

CellStats FinishCell(const OnePassSums& s, T95Cache& t95) {
  CellStats c;
  c.n = s.n;
  if (s.n == 0) {
    c.mean = c.stddev = c.ci95 = std::nan("");
    return c;
  }
  c.mean = s.sum / static_cast<double>(s.n);
  c.stddev = OnePassStddev(s);
  c.ci95 = Ci95HalfWidth(s.n, c.stddev, t95);
  return c;
}

}  // namespace dpw::stats
