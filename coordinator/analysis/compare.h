// `compare`: within each cell (every varied key but one fixed), every pair of values of
// that key (`--by`, default λ; any grid or sampled key, or `sweep` across sweeps) is
// compared on a per-job number (the return at one episode, or the mean of the last few)
// by Welch's unequal-variance t-test: the difference of means, its 95% confidence interval
// and a plain verdict. `compare --trend`: within each cell and value, each job's early
// returns against its late ones (a paired t-test): did it learn?
//
// Cells are matched by their parameter values: across several sweeps, `--by sweep` pairs
// the cells of equal parameters; with another key, `sweep` is one of the cell keys.
#pragma once

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "common/param.h"
#include "common/status.h"
#include "coordinator/analysis/grid_keys.h"
#include "coordinator/analysis/report.h"
#include "coordinator/analysis/table.h"
#include "coordinator/stats/welch.h"
#include "coordinator/store/results_store.h"

namespace dpw {

// Significance level of the verdicts (two-sided; the 95% interval excludes 0 iff p < it).
inline constexpr double kCompareAlpha = 0.05;

// One pair of values of the compared key in one cell. Value type.
struct Comparison {
  std::map<std::string, ParamValue> cell;  // the cell's values of the other varied keys
  ParamValue value_a, value_b;             // value_a before value_b (KeyLevels order)
  stats::SampleSummary a, b;               // the per-job values of each
  stats::WelchResult welch;                // of b − a
  int better = 0;       // 1: value_b significantly better, -1: value_a, 0: neither
  std::string verdict;  // one line, e.g. "λ=0.5 better than λ=0.25 (…)"
};

// The comparisons of one key. Value type.
struct ComparisonSet {
  std::string by;                      // the compared key
  std::vector<std::string> cell_keys;  // the other varied keys, in report order
  std::vector<Comparison> pairs;       // cells in first appearance order
};

// Compares every pair of values of `by` in every cell of `values` (jobs of one or more
// sweeps; with several, `sweep` is a key); jobs with a NaN value are left out. Keys are
// ordered by VariedKeys with `keys.spec`. InvalidArgument, listing the keys that vary,
// when `by` is unknown or does not vary; InvalidArgument when no cell has two values.
StatusOr<ComparisonSet> CompareBy(const std::vector<JobValue>& values, const std::string& by,
                                  const SweepKeys& keys = {});

// Returns the verdict line of one comparison of key `by`.
std::string CompareVerdict(const Comparison& c, const std::string& by);

// Returns a one-line description of what is compared under `rule`; `episodes`, when
// given (the selected jobs' episode counts), makes a train window longer than a job name
// the real one ("last 15 episodes" of 15-episode jobs).
std::string DescribeValueRule(const ValueRule& rule, const std::vector<int64_t>& episodes = {});

// What `compare` compares. Value type.
struct CompareOptions {
  std::vector<std::string> sweeps;  // one or more
  std::string by = "lambda";
  SweepKeys keys;
};

// Returns the comparisons of `options.sweeps` under `rule` as one table (columns: the
// cell keys, <by>_a, <by>_b, n_a, n_b, mean_a, mean_b; in CSV/JSON also sd_a, sd_b, diff,
// ci95, ci_low, ci_high, df, p, better_<by>; verdict). Errors name the sweeps: no done
// jobs, no values under the rule (e.g. no test returns), nothing to compare.
StatusOr<Table> ComparisonTable(ResultsStore& store, const CompareOptions& options,
                                const ValueRule& rule);

// Writes ComparisonTable to `out` as a table (with a header line), CSV or JSON.
Status WriteComparison(ResultsStore& store, const CompareOptions& options, const ValueRule& rule,
                       ReportFormat format, std::FILE* out);
// The same for one sweep, by λ.
Status WriteComparison(ResultsStore& store, const std::string& sweep, const ValueRule& rule,
                       ReportFormat format, std::FILE* out);

// One cell × value of the key: its jobs' late minus early values, paired by job. Value type.
struct LearningTrend {
  std::map<std::string, ParamValue> cell;  // the cell's values of the other varied keys
  ParamValue value;                        // the key's value
  stats::SampleSummary early, late, diff;  // per-job early values, late values, late − early
  double ci95 = 0.0;                       // half-width of the 95% CI of mean(diff)
  double p = 1.0;                          // two-sided p-value of mean(diff) ≠ 0
  bool valid = false;                      // false with fewer than 2 jobs
  std::string verdict;                     // e.g. "rises (+377.7 ± 27.3, p<0.001)"
};

// The trends of one key. Value type.
struct TrendSet {
  std::string by;
  std::vector<std::string> cell_keys;
  std::vector<LearningTrend> trends;
};

// Returns, per cell × value of `by` (cells in first-appearance order, values in KeyLevels
// order), the paired test of late − early. `early` and `late` are the same jobs in the
// same order; a job missing either value is left out. InvalidArgument when they do not
// pair up, or `by` is no key of them.
StatusOr<TrendSet> CompareEarlyLate(const std::vector<JobValue>& early,
                                    const std::vector<JobValue>& late,
                                    const std::string& by = "lambda", const SweepKeys& keys = {});

// Reads the sweeps' first and last `window` values of `metric` per job (episodes for
// train, recorded test returns for test), tests late − early per cell × value of
// options.by, and writes the result to `out` as a table, CSV or JSON. Errors name the
// sweeps, as WriteComparison's.
Status WriteTrend(ResultsStore& store, const CompareOptions& options, Metric metric, int64_t window,
                  ReportFormat format, std::FILE* out);
// The same for one sweep, by λ.
Status WriteTrend(ResultsStore& store, const std::string& sweep, Metric metric, int64_t window,
                  ReportFormat format, std::FILE* out);

}  // namespace dpw
