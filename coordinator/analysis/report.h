// Human- and machine-readable reports of a results DB: results tables, status, export.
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

// A "running" sweep whose coordinator's heartbeat is older than this is not running.
inline constexpr double kCoordinatorGoneAfterS = 15.0;

// Returns "" when `sweep`'s coordinator may still be running it, else the state that
// `status` shows: "not running (coordinator last seen 3 min ago)". Gone: the sweep is
// "running" and its heartbeat is older than kCoordinatorGoneAfterS, or its recorded host
// is `this_host` and `pid_alive` says its pid is not. A sweep without a recorded
// coordinator (an older build's) is taken as running.
std::string CoordinatorGoneState(const SweepRecord& sweep, const std::string& this_host,
                                 bool (*pid_alive)(int64_t pid));

// True unless no process `pid` exists on this host.
bool PidIsAlive(int64_t pid);
// Returns this host's name ("" when it cannot be read).
std::string LocalHostName();

// Returns "12 s", "3 min", "5 h" or "2 days" for a non-negative age in seconds.
std::string AgeText(double seconds);

// Writes the state of `sweep` (jobs by state, curve rows, CPU time; throughput and ETA
// while its coordinator runs) to `out`.
Status WriteStatus(ResultsStore& store, const SweepRecord& sweep, std::FILE* out);

// Writes every curve row of `sweep`'s done jobs in long format (CSV with a header, or a
// JSON array of objects) to `out`.
Status WriteExport(ResultsStore& store, const std::string& sweep, ReportFormat format, std::FILE* out);

}  // namespace dpw
