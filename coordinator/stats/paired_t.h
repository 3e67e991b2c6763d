// The paired two-sided t-test of `compare --trend`: is the mean of per-job differences
// (late − early) 0? Over Student's t (student_t.h) with n − 1 degrees of freedom. Pure.
#pragma once

#include "coordinator/stats/welch.h"

namespace dpw::stats {

// The paired test of one sample of differences. Value type.
struct PairedResult {
  bool valid = false;  // false with fewer than 2 differences
  double ci95 = 0.0;   // half-width of the 95% confidence interval of mean(diff)
  double p = 1.0;      // two-sided p-value of mean(diff) ≠ 0
};

// Returns the paired test of the differences summarised by `diff`: se = √(var/n), ci95 =
// t_{0.975}(n − 1)·se, p = 2·(1 − P(T ≤ |mean|/se)). With variance 0 the mean is exact:
// ci95 = 0, p = 0 (or 1 when the mean is 0).
PairedResult PairedTTest(const SampleSummary& diff);

}  // namespace dpw::stats
