// Student's paired t-test of two samples on the same units (here: two cells on the same
// seeds). Pure function; not wired into anything yet (docs/adaptive.md).
#pragma once

#include <cstdint>
#include <vector>

namespace dpw::adaptive {

// The paired t-test of mean(a − b) ≠ 0. Value type.
struct PairedTResult {
  int64_t n = 0;           // the pairs
  double mean_diff = 0.0;  // mean of a_i − b_i
  double sd_diff = 0.0;    // sample standard deviation of a_i − b_i (n − 1 denominator)
  double t = 0.0;          // mean_diff / (sd_diff / √n); ±inf when sd_diff = 0 ≠ mean_diff
  double df = 0.0;         // n − 1
  double p = 1.0;          // two-sided p-value: P(|T_df| ≥ |t|)
};

// Returns the paired t-test of `a` against `b`; requires a.size() == b.size() >= 2 and
// finite values. Assumes the differences a_i − b_i independent and normal with a common
// variance. With all differences equal the difference is exact: p = 0, or p = 1 and t = 0
// when they are all 0. Sums run in index order, so equal inputs give equal bits.
PairedTResult PairedTTest(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace dpw::adaptive
