// Small exact statistics for comparisons: sample summaries and Welch's unequal-variance
// t-test, over Student's t distribution (student_t.h) for any (non-integer) degrees of
// freedom; python/dpwsweep/stats.py (summarize, welch_test) mirrors them. Pure functions.
#pragma once

#include <cstdint>

#include "coordinator/stats/student_t.h"

namespace dpw::stats {

// Summary of one sample: size, mean and sample variance (n − 1 denominator). Value type.
struct SampleSummary {
  int64_t n = 0;
  double mean = 0.0;
  double variance = 0.0;
};

// Returns the summary of `n` values at `x`. NaN values are not allowed.
SampleSummary Summarize(const double* x, int64_t n);

// Returns the sample standard deviation of `s`, √variance; NaN with fewer than 2 values.
double SampleStddev(const SampleSummary& s);

// Welch's two-sided t-test of mean(b) − mean(a). Value type.
struct WelchResult {
  bool valid = false;  // false when either sample has fewer than 2 values
  double diff = 0.0;   // mean(b) − mean(a)
  double se = 0.0;     // √(var_a/n_a + var_b/n_b)
  double df = 0.0;     // Welch–Satterthwaite degrees of freedom
  double ci95 = 0.0;   // half-width of the 95% confidence interval of diff
  double p = 1.0;      // two-sided p-value of diff ≠ 0
};

// Returns Welch's test of b against a. With both variances 0 the difference is exact:
// df = n_a + n_b − 2, ci95 = 0, p = 0 (or 1 when diff = 0).
WelchResult WelchTest(const SampleSummary& a, const SampleSummary& b);

}  // namespace dpw::stats
