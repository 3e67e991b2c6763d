// The value types and constants of the SQLite results store (docs/design.md §8): what
// ResultsReader returns and ResultsWriter records. No SQL here.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/curve.h"
#include "common/job.h"
#include "common/param.h"

namespace dpw {

// The schema version this build writes; an older file is migrated, a newer one refused.
// Version 2 added the running coordinator's host, pid and heartbeat to `sweeps`; version 3
// the table `checkpoints`; version 4 sweep notes and tags, run claims, job starts and the
// sweep each worker serves; version 5 every parameter as a column of the views; version 6
// the table `attempt_failures` (every failed attempt of a job, kept across retries);
// version 7 each sweep's counts by state and per worker (`sweep_counts`,
// `sweep_worker_done`), kept by the writer in the same transaction as every change.
inline constexpr int kStoreSchemaVersion = 7;
// A read-only open reads files of this version or newer (up to kStoreSchemaVersion).
inline constexpr int kStoreSchemaOldestReadable = 1;
// While it runs a sweep, a coordinator refreshes the sweep's heartbeat at least this often.
inline constexpr double kCoordinatorHeartbeatS = 2.0;
// PRAGMA application_id of a dpwsweep DB ("DPWS"): anything else is a foreign file.
inline constexpr int32_t kStoreApplicationId = 0x44505753;

// A job's state in the store.
enum class JobState { kPending, kRunning, kDone, kFailed };
// Returns "pending", "running", "done" or "failed".
const char* JobStateName(JobState s);

// One sweep's row. Value type.
struct SweepRecord {
  std::string name;
  std::string task;
  std::string spec;  // the spec text as given
  int64_t n_jobs = 0;
  std::string state;        // "running", "done", "failed", "interrupted"
  std::string created_at;   // ISO-8601 UTC, set by the store on insert
  std::string finished_at;  // empty while unfinished
  // The coordinator that last ran it (ClaimSweep), empty/0 when none was recorded.
  std::string coordinator_host;
  int64_t coordinator_pid = 0;
  // Seconds since that coordinator's last heartbeat, by this host's clock; NaN when none.
  double heartbeat_age_s = 0.0;
  // Schema 4 (empty/NaN in older files): the note and tags (sorted); when the latest run
  // claimed the sweep, and how long that run lasted: to finished_at, or to now while
  // unfinished (NaN when never claimed).
  std::string note;
  std::vector<std::string> tags;
  std::string claimed_at;
  double run_seconds = 0.0;
};

// A job to record as a member of a sweep. Value type.
struct NewJob {
  std::string id;                          // JobId(job)
  Job job;                                 // complete
  std::map<std::string, ParamValue> cell;  // the grid values of its cell
};

// A job as stored, with what a scheduler needs to continue it. Value type.
struct StoredJob {
  std::string id;
  Job job;
  JobState state = JobState::kPending;
  int64_t attempts = 0;        // assignments so far
  int64_t failures = 0;        // failed attempts so far
  std::string error;           // last error
  int64_t resume_at = 0;       // > 0: a checkpoint is stored, rows [0, resume_at) with it
  uint64_t resume_digest = 0;  // … and the digest state of those rows
};

// A job that became a member of a sweep (AddSweepJobsAt): its index in the expansion
// and its state (`job` left empty). Value type.
struct NewMember {
  uint64_t index = 0;
  StoredJob stored;
};

// A failed job of a sweep, for the list of failures. Value type.
struct FailedJob {
  std::string id;
  uint64_t seed = 0;
  std::map<std::string, ParamValue> cell;  // its cell's grid and sampled values
  int64_t attempts = 0;                    // assignments so far
  std::string error;                       // the last attempt's error
};

// One failed attempt of a job (table attempt_failures, schema v6). Value type.
struct AttemptFailure {
  int64_t attempt = 0;
  std::string worker;
  std::string error;
  std::string at;  // ISO-8601 UTC
};

// A job's stored checkpoint. Value type.
struct StoredCheckpoint {
  int64_t next_episode = 0;
  uint64_t digest_state = 0;
  std::vector<uint8_t> record;  // the worker's record, opaque here
};

// A worker as last seen. Value type.
struct WorkerRecord {
  std::string id;
  std::string host;
  int64_t pid = 0;
  int64_t slots = 0;
  std::string version;
  int64_t jobs_done = 0;  // read back only: counted by WorkerJobsDone, not taken from here
  std::string sweep;      // the sweep it serves or last served (WorkerSeen); empty: none
};

// A worker as one sweep sees it (SweepWorkers). Value type.
struct SweepWorker {
  std::string id, host;
  int64_t slots = 0;
  int64_t done = 0;      // jobs of the sweep it did
  int64_t held = 0;      // jobs of the sweep assigned to it now (queued or started there)
  int64_t started = 0;   // … of which it has reported a first curve chunk of
  bool serving = false;  // it serves the sweep now, seen within the live window
  bool set_aside = false;
  double last_seen_age_s = 0.0;  // since it was last recorded, by this host's clock; NaN: never
};

// What DeleteSweep removes (or removed). Value type.
struct SweepFootprint {
  int64_t jobs = 0;        // the sweep's members
  int64_t own_jobs = 0;    // … held by no other sweep: deleted with their rows
  int64_t curve_rows = 0;  // curve rows of those jobs
};

// Counts of one sweep's jobs by state, plus curve rows stored. Value type.
struct SweepProgress {
  int64_t pending = 0, running = 0, done = 0, failed = 0;
  int64_t episodes_stored = 0;
  double cpu_seconds = 0.0;  // Σ over done jobs
};

// The activity of one sweep's latest run, for `status`. Value type.
struct SweepActivity {
  int64_t live_workers = 0;    // workers serving the sweep, recorded within the window
  int64_t live_set_aside = 0;  // … of which set aside (they get no work)
  int64_t run_workers = 0;     // workers that served it last (whenever recorded)
  int64_t set_aside = 0;       // … of which set aside
  int64_t done_this_run = 0;   // the sweep's jobs finished since its latest claim
};

// One parameter cell's final performance (docs/design.md §8 view `cell_final`). Value type.
struct CellResult {
  std::string sweep;
  std::map<std::string, ParamValue> cell;    // grid (and sampled) values
  std::map<std::string, ParamValue> params;  // every parameter of the cell's jobs
  int64_t episodes = 0;                      // the cell's jobs' episodes (the most)
  int64_t seeds_done = 0;
  double mean = 0.0;    // mean over done jobs of the job's final performance
  double stddev = 0.0;  // sample standard deviation (0 when one seed)
  double ci95 = 0.0;    // 95% half-width, Student t with seeds_done − 1 d.o.f. (0 when one seed)
  int64_t n_test = 0;   // done jobs with a test return
  double mean_test = 0.0;  // the same for the last test_return, NaN when no job has one
  double stddev_test = 0.0;
  double ci95_test = 0.0;
};

// One long-format curve row of an export. Value type.
struct ExportRow {
  std::string sweep;
  std::string job_id;
  uint64_t seed = 0;
  std::map<std::string, ParamValue> cell;    // grid (and sampled) values
  std::map<std::string, ParamValue> params;  // every parameter of the job
  EpisodeStats stats;
};

// Which return a curve statistic is over: every episode's train_return, or the
// test_return of the episodes where a greedy evaluation ran (eval_every).
enum class Metric { kTrain, kTest };

// One episode of a cell's mean curve (view curve_stats). Value type.
struct CurvePoint {
  int64_t episode = 0;
  int64_t n = 0;  // done jobs with a value at this episode (≥ 1)
  double mean = 0.0;
  double stddev = 0.0;  // sample standard deviation; 0 when n == 1
  double ci95 = 0.0;    // Student t half-width, t95(n − 1) · stddev / √n; 0 when n == 1
};

// One parameter cell's mean curve over its done jobs. Value type.
struct CellCurve {
  std::string sweep;
  std::map<std::string, ParamValue> cell;    // grid (and sampled) values
  std::map<std::string, ParamValue> params;  // every parameter of the cell's jobs
  double lambda = 0.0;                       // the cell's λ (grid value or fixed parameter)
  std::vector<CurvePoint> points;            // ascending episodes, only those with n ≥ 1
};

// How one number per job is taken from its curve (for comparisons). Value type.
struct ValueRule {
  Metric metric = Metric::kTrain;
  int64_t at_episode = -1;  // ≥ 0: the return at this episode (0-based); else `last`
  int64_t last = 20;        // ≥ 1: mean of the last `last` episodes (train) or of the last
                            // `last` recorded test returns (test)
  bool from_start = false;  // with at_episode < 0: the first `last` instead of the last
};

// One done job's value under a ValueRule. Value type.
struct JobValue {
  std::string sweep;
  std::map<std::string, ParamValue> cell;    // grid (and sampled) values
  std::map<std::string, ParamValue> params;  // every parameter of the job
  double lambda = 0.0;
  uint64_t seed = 0;
  int64_t episodes = 0;
  double value = 0.0;  // NaN when the job has none (episode beyond it, no test there)
};

// One job of a sweep as listed (the dashboard's job list). Value type.
struct JobListing {
  std::string id;
  uint64_t seed = 0;
  std::map<std::string, ParamValue> cell;  // the varied values of its cell
  JobState state = JobState::kPending;
  int64_t attempts = 0, failures = 0;
  std::string worker;  // of its current or last attempt ("" when never assigned)
  std::string error;   // its last error
  double cpu_seconds = 0.0;
};

// A job in full (the dashboard's job page). Value type.
struct JobDetail {
  JobListing summary;  // `cell` empty: a job may be in several sweeps
  std::string task;
  int64_t episodes = 0;
  std::map<std::string, ParamValue> params;  // every parameter
  std::string assigned_at, finished_at, digest;
  std::vector<std::string> sweeps;  // the sweeps it belongs to, oldest first
};

}  // namespace dpw
