// Small exact statistics for comparing λ values: Student's t distribution for any
// (non-integer) degrees of freedom, and Welch's unequal-variance t-test. Pure functions.
#pragma once

#include <cstdint>

namespace dpw {

// Returns P(T ≤ t) for Student's t with `df` > 0 degrees of freedom (regularized
// incomplete beta by continued fraction; absolute error below 1e-13). NaN for df ≤ 0.
double StudentTCdf(double t, double df);

// Returns the t with StudentTCdf(t, df) = p, for 0 < p < 1 and df > 0 (bisection to full
// double precision of the CDF). NaN outside that domain.
double StudentTQuantile(double p, double df);

// Summary of one sample: size, mean and sample variance (n − 1 denominator). Value type.
struct SampleSummary {
  int64_t n = 0;
  double mean = 0.0;
  double variance = 0.0;
};

// Returns the summary of `n` values at `x`. NaN values are not allowed.
SampleSummary Summarize(const double* x, int64_t n);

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

}  // namespace dpw
