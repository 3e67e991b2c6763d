// `status`: where one sweep stands — its jobs by state (running apart from queued on a
// worker), the rate and ETA of its latest run, the workers serving it — as text or JSON.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "common/status.h"
#include "coordinator/store/results_reader.h"

namespace dpw {

// A "running" sweep whose coordinator's heartbeat is older than this is not running.
inline constexpr double kCoordinatorGoneAfterS = 15.0;
// A worker recorded within this many seconds is live (a coordinator records its workers
// every 5 s or so).
inline constexpr double kWorkerLiveWindowS = 15.0;

// Returns "" when `sweep`'s coordinator may still be running it, else the state that
// `status` shows: "not running (coordinator last seen 3 min ago)". Gone: the sweep is
// "running" and its heartbeat is older than kCoordinatorGoneAfterS, or its recorded host
// is `this_host` and `pid_alive` says its pid is not. A sweep without a recorded
// coordinator (an older build's) is taken as running.
std::string CoordinatorGoneState(const SweepRecord& sweep, const std::string& this_host,
                                 bool (*pid_alive)(int64_t pid));
// Returns CoordinatorGoneState's verdict with this host's name and processes.
std::string GoneStateNow(const SweepRecord& sweep);
// Returns true iff `sweep` is "running" and its coordinator may still be running it, as
// CoordinatorGoneState decides with this host's name and processes.
bool RunningNow(const SweepRecord& sweep);

// Returns `text` with `indent` after each of its newlines (a note under its label).
std::string IndentedLines(const std::string& text, const std::string& indent);

// Returns "12 s", "3 min", "5 h" or "2 days" for a non-negative age in seconds.
std::string AgeText(double seconds);

// One worker's part in a sweep as `status` shows it. Value type.
struct StatusWorker {
  SweepWorker worker;
  int64_t running = 0, queued = 0;  // of its `held` jobs
};

// What `status` says about one sweep. Value type.
struct StatusReport {
  SweepRecord sweep;
  bool alive = false;       // "running" with a coordinator that may be running it
  std::string shown_state;  // the state, or "not running (coordinator last seen …)"
  int64_t total = 0, done = 0, failed = 0, pending = 0;
  int64_t running = 0;  // started on a worker
  int64_t queued = 0;   // assigned to a worker that has not started them
  int64_t episodes_stored = 0, checkpoints = 0;
  double cpu_seconds = 0.0;
  int64_t done_this_run = 0;
  double run_seconds = 0.0;  // the latest run's running time; NaN when unknown
  double rate = 0.0;         // done_this_run ÷ run_seconds (jobs/s); NaN when unknown
  double eta_s = 0.0;        // left ÷ rate while alive; NaN otherwise
  int64_t live_workers = 0, set_aside = 0;  // serving it now (0 unless alive)
  int64_t run_workers = 0, run_set_aside = 0;  // that served its latest run (when not alive)
  std::vector<StatusWorker> workers;
  bool snapshot = false;  // the DB was read as an immutable snapshot
};

// Returns the report from what the store says. `gone` is CoordinatorGoneState's verdict.
// Rate: jobs done since the latest claim over that run's running time (to now while
// alive, to the last heartbeat when the coordinator is gone, to finished_at after it).
// Running: per worker, the jobs it reported started, or, while alive, as many of the jobs
// it holds as it has slots if more (a job that ends within its first chunk is never
// reported started; workers run what they hold in order). Pure.
StatusReport BuildStatusReport(const SweepRecord& sweep, const SweepProgress& progress,
                               const SweepActivity& activity,
                               const std::vector<SweepWorker>& workers, int64_t checkpoints,
                               const std::string& gone);

// Reads `sweep`'s report from `store`.
StatusOr<StatusReport> ReadStatusReport(ResultsReader& store, const SweepRecord& sweep);
// Reads `sweep`'s report from `store`, with `progress` (read by the caller) for its job
// counts, stored curve rows and CPU time.
StatusOr<StatusReport> ReadStatusReportWith(ResultsReader& store, const SweepRecord& sweep,
                                            const SweepProgress& progress);

// Returns the report as the lines `status` prints.
std::string StatusText(const StatusReport& r);
// Returns the report as one JSON object (indented with `indent` ≥ 0, one line with -1),
// without a trailing newline; fields as docs/commands.md lists them.
std::string StatusJson(const StatusReport& r, int indent);

}  // namespace dpw
