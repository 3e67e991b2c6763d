// The statistics of one cell (or cell × episode) exactly as the DB's views define them
// (coordinator/store/schema.cc: curve_stats, cell_final; StddevExpr, Ci95Expr): values
// accumulated in a given order into one-pass sums, finished into n, mean (Σx / n), the
// sample standard deviation by Σx² − (Σx)²/n (exactly 0 when every value is equal) and
// the 95% half-width t95(n − 1)·stddev/√n. The store's CellResults and MeanCurves use it;
// python/dpwsweep/stats.py (view_stats) mirrors it. Pure functions.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>

#include "coordinator/stats/t95.h"

namespace dpw::stats {

// Running sums of one cell's values, in the order added (the views' SUM order). Value type.
struct OnePassSums {
  int64_t n = 0;
  double sum = 0.0, sum2 = 0.0;
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  // Adds value `x`.
  void Add(double x) {
    ++n;
    sum += x;
    sum2 += x * x;
    min = std::min(min, x);
    max = std::max(max, x);
  }
  // Adds the values of `o` (summed apart: the sums of another order of the same values).
  void Merge(const OnePassSums& o) {
    n += o.n;
    sum += o.sum;
    sum2 += o.sum2;
    min = std::min(min, o.min);
    max = std::max(max, o.max);
  }
};

// One cell's statistics. Value type.
struct CellStats {
  int64_t n = 0;
  double mean = 0.0, stddev = 0.0, ci95 = 0.0;
};

// Returns StddevExpr's value of `s` for n > 1: √max(0, (Σx² − (Σx)²/n)/(n − 1)), exactly 0
// when every value is equal; 0 for n <= 1 (where the view has NULL).
double OnePassStddev(const OnePassSums& s);

// Returns Ci95Expr's value for `n` values of standard deviation `stddev`: T95Factor(n − 1)
// · stddev / √n for n > 1; 0 for n <= 1 (where the view has NULL).
double Ci95HalfWidth(int64_t n, double stddev, T95Cache& t95);

// Returns the statistics of `s`: mean Σx / n, OnePassStddev and Ci95HalfWidth (0 for one
// value); mean, stddev and ci95 NaN without values.
CellStats FinishCell(const OnePassSums& s, T95Cache& t95);

}  // namespace dpw::stats
