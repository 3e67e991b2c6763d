// `compare`: within each cell (every grid value but λ fixed), every pair of λ values is
// compared on a per-job number (the return at one episode, or the mean of the last few)
// by Welch's unequal-variance t-test: the difference of means, its 95% confidence
// interval and a plain verdict. `compare --trend`: within each cell and λ, each job's
// early returns against its late ones (a paired t-test): did it learn?
#pragma once

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "common/param.h"
#include "common/status.h"
#include "coordinator/analysis/report.h"
#include "coordinator/analysis/stats.h"
#include "coordinator/store/results_store.h"

namespace dpw {

// Significance level of the verdicts (two-sided; the 95% interval excludes 0 iff p < it).
inline constexpr double kCompareAlpha = 0.05;

// One pair of λ values of one cell. Value type.
struct LambdaComparison {
  std::map<std::string, ParamValue> cell;  // the cell's grid values other than λ
  double lambda_a = 0.0, lambda_b = 0.0;   // lambda_a < lambda_b
  SampleSummary a, b;                      // the per-job values of each λ
  WelchResult welch;                       // of b − a
  double better = 0.0;                     // the significantly better λ; NaN when none
  std::string verdict;                     // one line, e.g. "λ=0.5 better than λ=0.25 (…)"
};

// Returns every pair of λ values (ascending) in every cell of `values`, cells in first
// appearance order; jobs with a NaN value are left out. InvalidArgument when no cell has
// two λ values with values.
StatusOr<std::vector<LambdaComparison>> CompareLambdas(const std::vector<JobValue>& values);

// Returns the verdict line of one comparison (see LambdaComparison::verdict).
std::string CompareVerdict(const LambdaComparison& c);

// Returns a one-line description of what is compared under `rule`.
std::string DescribeValueRule(const ValueRule& rule);

// Reads `sweep`'s job values under `rule`, compares them and writes the comparisons to
// `out` as a table (with a header line), CSV or JSON. Errors name the sweep: no done
// jobs, no values under the rule (e.g. no test returns), nothing to compare.
Status WriteComparison(ResultsStore& store, const std::string& sweep, const ValueRule& rule,
                       ReportFormat format, std::FILE* out);

// One cell × λ: its jobs' late minus early values, paired by job. Value type.
struct LearningTrend {
  std::map<std::string, ParamValue> cell;  // the cell's grid values other than λ
  double lambda = 0.0;
  SampleSummary early, late, diff;  // per-job early values, late values, late − early
  double ci95 = 0.0;                // half-width of the 95% CI of mean(diff)
  double p = 1.0;                   // two-sided p-value of mean(diff) ≠ 0
  bool valid = false;               // false with fewer than 2 jobs
  std::string verdict;              // e.g. "rises (+377.7 ± 27.3, p<0.001)"
};

// Returns, per cell × λ in first-appearance order, the paired test of late − early.
// `early` and `late` are the same jobs in the same order (JobValues of one sweep); a job
// missing either value is left out. InvalidArgument when they do not pair up.
StatusOr<std::vector<LearningTrend>> CompareEarlyLate(const std::vector<JobValue>& early,
                                                      const std::vector<JobValue>& late);

// Reads `sweep`'s first and last `window` values of `metric` per job (episodes for train,
// recorded test returns for test), tests late − early per cell × λ, and writes the result
// to `out` as a table, CSV or JSON. Errors name the sweep, as WriteComparison's.
Status WriteTrend(ResultsStore& store, const std::string& sweep, Metric metric, int64_t window,
                  ReportFormat format, std::FILE* out);

}  // namespace dpw
