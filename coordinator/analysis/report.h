// Human- and machine-readable reports of a results DB: results tables and export
// (status: status_report.h).
#pragma once

#include <cstdio>
#include <string>

#include "common/status.h"
#include "coordinator/store/results_store.h"

namespace dpw {

// Output formats of `results` and `export`.
enum class ReportFormat { kTable, kCsv, kJson };

// Writes the per-cell results of `sweep` (seeds done, final mean ± 95% CI over the last
// `window` episodes of each job) to `out`.
Status WriteResults(ResultsStore& store, const std::string& sweep, ReportFormat format,
                    int64_t window, std::FILE* out);

// Writes every curve row of `sweep`'s done jobs in long format (CSV with a header, or a
// JSON array of objects) to `out`.
Status WriteExport(ResultsStore& store, const std::string& sweep, ReportFormat format, std::FILE* out);

}  // namespace dpw
