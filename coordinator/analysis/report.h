// Human- and machine-readable reports of a results DB: results tables and export
// (status: status_report.h).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "common/status.h"
#include "coordinator/analysis/grid_keys.h"
#include "coordinator/analysis/report_format.h"
#include "coordinator/analysis/table.h"
#include "coordinator/store/results_reader.h"

namespace dpw {

// What `results` and `export` report on. Value type.
struct ReportOptions {
  std::vector<std::string> sweeps;  // one or more, rows in this order
  int64_t window = 20;              // results: episodes at the end of each job to average
  SweepKeys keys;                   // key orders (from the specs and task schemas)
};

// Returns the per-cell results of the sweeps as one table: columns sweep, every parameter
// (keys.params order, then any other by name), seeds_done, final_window (min(window,
// episodes)), final_mean, final_stddev, final_ci95, test_n, test_mean, test_stddev,
// test_ci95 (empty when no test return); the text table shows the varied keys (spec
// order) with a line of the fixed values, and mean ± 95% CI.
StatusOr<Table> ResultsTable(ResultsReader& store, const ReportOptions& options);
// Writes ResultsTable to `out` in `format`.
Status WriteResults(ResultsReader& store, const ReportOptions& options, ReportFormat format,
                    std::FILE* out);
// The same for one sweep with the data's key order.
Status WriteResults(ResultsReader& store, const std::string& sweep, ReportFormat format,
                    int64_t window, std::FILE* out);

// Writes every curve row of the sweeps' done jobs in long format (CSV with a header, or a
// JSON array of objects) to `out`, row by row: sweep, job_id, seed, every parameter
// (keys.params order; without it, the first job's parameters by name), episode,
// train_return, test_return, steps, n_states, n_actions. Exports of sweeps of one task
// have the same columns, so they concatenate.
Status WriteExport(ResultsReader& store, const ReportOptions& options, ReportFormat format,
                   std::FILE* out);
// The same for one sweep.
Status WriteExport(ResultsReader& store, const std::string& sweep, ReportFormat format,
                   std::FILE* out);

}  // namespace dpw
