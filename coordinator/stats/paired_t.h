// The paired two-sided t-test: is the mean of per-unit differences 0? Used by `compare
// --trend` (per-job late − early) and by racing (two cells on the same seeds,
// coordinator/adaptive/). Over Student's t (student_t.h) with n − 1 degrees of freedom.
// Assumes the differences independent and normal with a common variance. Pure.
#pragma once

#include <vector>

#include "coordinator/stats/welch.h"

namespace dpw::stats {

// The paired test of one sample of differences. Value type.
struct PairedResult {
  bool valid = false;  // false with fewer than 2 differences
  double mean = 0.0;   // mean(diff)
  double sd = 0.0;     // sample standard deviation of diff (n − 1 denominator)
  double t = 0.0;      // mean / (sd / √n); ±inf when sd = 0 ≠ mean, 0 when both are 0
  double df = 0.0;     // n − 1
  double ci95 = 0.0;   // half-width of the 95% confidence interval of mean(diff)
  double p = 1.0;      // two-sided p-value of mean(diff) ≠ 0
};

// Returns the paired test of the differences summarised by `diff`: se = √(var/n), ci95 =
// t_{0.975}(n − 1)·se, p = 2·(1 − P(T ≤ |mean|/se)). With variance 0 the mean is exact:
// ci95 = 0, p = 0 (or 1 when the mean is 0).
PairedResult PairedTTest(const SampleSummary& diff);

// Returns the paired test of a_i − b_i (Summarize of the differences in index order, then
// PairedTTest); requires a.size() == b.size().
PairedResult PairedTTest(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace dpw::stats
