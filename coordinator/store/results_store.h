// The SQLite results store (DESIGN §8): the only place that knows SQL. The coordinator
// is the single writer (one connection, WAL, synchronous=NORMAL, batched transactions);
// status/results/export and users' sqlite3 shells read concurrently.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/curve.h"
#include "common/job.h"
#include "common/param.h"
#include "common/status.h"

namespace dpw {

// The schema version this build writes; an older file is migrated, a newer one refused.
// Version 2 added the running coordinator's host, pid and heartbeat to `sweeps`; version 3
// the table `checkpoints`; version 5 every parameter as a column of the views.
inline constexpr int kStoreSchemaVersion = 5;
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
  std::string spec;         // the spec text as given
  int64_t n_jobs = 0;
  std::string state;        // "running", "done", "failed", "interrupted"
  std::string created_at;   // ISO-8601 UTC, set by the store on insert
  std::string finished_at;  // empty while unfinished
  // The coordinator that last ran it (ClaimSweep), empty/0 when none was recorded.
  std::string coordinator_host;
  int64_t coordinator_pid = 0;
  // Seconds since that coordinator's last heartbeat, by this host's clock; NaN when none.
  double heartbeat_age_s = 0.0;
};

// A job to record as a member of a sweep. Value type.
struct NewJob {
  std::string id;                             // JobId(job)
  Job job;                                    // complete
  std::map<std::string, ParamValue> cell;     // the grid values of its cell
};

// A job as stored, with what a scheduler needs to continue it. Value type.
struct StoredJob {
  std::string id;
  Job job;
  JobState state = JobState::kPending;
  int64_t attempts = 0;   // assignments so far
  int64_t failures = 0;   // failed attempts so far
  std::string error;      // last error
  int64_t resume_at = 0;  // > 0: a checkpoint is stored, rows [0, resume_at) with it
  uint64_t resume_digest = 0;  // … and the digest state of those rows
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
  int64_t jobs_done = 0;
};

// Counts of one sweep's jobs by state, plus curve rows stored. Value type.
struct SweepProgress {
  int64_t pending = 0, running = 0, done = 0, failed = 0;
  int64_t episodes_stored = 0;
  double cpu_seconds = 0.0;  // Σ over done jobs
};

// Recent activity of one sweep, for `status`. Value type.
struct SweepActivity {
  int64_t live_workers = 0;     // workers recorded within the last `live_window_s`
  int64_t set_aside = 0;        // … of which set aside (they get no work)
  int64_t done_recently = 0;    // the sweep's jobs finished within the last `rate_window_s`
  double rate_window_s = 0;
};

// One parameter cell's final performance (DESIGN §8 view `cell_final`). Value type.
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
  double lambda = 0.0;                     // the cell's λ (grid value or fixed parameter)
  std::vector<CurvePoint> points;          // ascending episodes, only those with n ≥ 1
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

// A results DB file. Open() in kReadWrite creates or migrates the schema; kReadOnly never
// writes (and never blocks the writer). Not thread-safe; copying disabled.
class ResultsStore {
 public:
  // kReadWriteExisting: kReadWrite for a file that must be a results DB already (resume).
  enum class Mode { kReadWrite, kReadOnly, kReadWriteExisting };

  // Opens `path`. Errors (the file untouched): Corruption with SQLite's words for a
  // damaged file ("database disk image is malformed", "file is not a database"), "not a
  // dpwsweep results DB" for another application's SQLite file (application_id), or a
  // schema newer than this build; NotFound for a missing file in kReadOnly ("no such DB:
  // PATH" in kReadWriteExisting), Corruption "PATH is empty: …" for an empty file in
  // kReadWriteExisting; IoError otherwise; each naming the path. kReadOnly opens the
  // file read-only (SQLITE_OPEN_READONLY); where the WAL index (-shm) can be neither
  // opened nor created (a read-only file system) and no WAL content exists, it reads the
  // file as an immutable snapshot (see snapshot()).
  static StatusOr<std::unique_ptr<ResultsStore>> Open(const std::string& path, Mode mode);
  ~ResultsStore();
  ResultsStore(const ResultsStore&) = delete;
  ResultsStore& operator=(const ResultsStore&) = delete;

  // --- sweeps and their jobs (each its own committed transaction) ---

  // Records `sweep` (state "running") if no sweep of that name exists. If one exists with
  // the same spec text, sets its state back to "running" and succeeds; with another spec,
  // InvalidArgument naming the sweep.
  Status PutSweep(const SweepRecord& sweep);
  // Returns the sweep named `name`, or nullopt.
  StatusOr<std::optional<SweepRecord>> GetSweep(const std::string& name);
  // Returns every sweep, oldest first.
  StatusOr<std::vector<SweepRecord>> ListSweeps();
  // Sets a sweep's state; a final state ("done", "failed", "interrupted") sets finished_at
  // and ends a claim of the sweep.
  Status SetSweepState(const std::string& name, const std::string& state);
  // Marks sweep `name` running by this process: records this host, pid and a heartbeat,
  // which MaybeFlush() then refreshes every kCoordinatorHeartbeatS (inside the open
  // transaction, or in one of its own when none is open) until a final SetSweepState.
  Status ClaimSweep(const std::string& name);
  // Adds `jobs` to sweep `sweep`: a job already stored (same id, from any sweep) keeps its
  // state and rows; only the membership is added. Idempotent.
  Status AddSweepJobs(const std::string& sweep, const std::vector<NewJob>& jobs);
  // Returns every job of `sweep` with its state, in membership insertion order. Jobs
  // are rebuilt from their stored parameters; `schema_of` gives the task's schema.
  StatusOr<std::vector<StoredJob>> LoadSweepJobs(
      const std::string& sweep, const std::function<const TaskSchema*(const std::string&)>& schema_of);

  // Returns the id, state, attempts, failures and error of every job of `sweep`, in
  // membership order, without rebuilding the jobs (`job` is left empty).
  StatusOr<std::vector<StoredJob>> LoadSweepJobStates(const std::string& sweep);

  // --- the hot path: buffered in one open transaction, committed by Flush() or when
  // MaybeFlush() finds it older than 100 ms or over 5 000 statements ---

  // Marks job `id` running on `worker` as attempt `attempt` (≥ 1, one more than any
  // attempt recorded before) and deletes any curve rows an earlier attempt left at or
  // after `keep_below` (the attempt's first episode; 0 also drops the checkpoint).
  Status JobAssigned(const std::string& id, int64_t attempt, const std::string& worker,
                     int64_t keep_below = 0);
  // Appends curve rows of job `id` (episodes must not exist yet for the job).
  Status AppendCurve(const std::string& id, const EpisodeStats* rows, size_t n);
  // Marks job `id` done with its digest and CPU seconds.
  Status JobDone(const std::string& id, uint64_t digest, double cpu_seconds);
  // Marks job `id` pending again (to be retried) with `failures` and `error`; deletes
  // its curve rows of episodes ≥ `keep_below` (with 0, all of them and its checkpoint).
  Status JobRetry(const std::string& id, int64_t failures, const std::string& error,
                  int64_t keep_below = 0);
  // Marks job `id` failed for good with `failures` and `error`; deletes its curve rows
  // of episodes ≥ `keep_below` (an attempt's rows are verified only when it ends well;
  // with 0, all of them and its checkpoint).
  Status JobFailed(const std::string& id, int64_t failures, const std::string& error,
                   int64_t keep_below = 0);
  // Stores (replaces) job `id`'s checkpoint: `record` resumes it at `next_episode` (> 0),
  // every row before which is stored (in this transaction or an earlier one), with
  // `digest_state` the digest of those rows.
  Status SaveCheckpoint(const std::string& id, int64_t next_episode, uint64_t digest_state,
                        const std::vector<uint8_t>& record);
  // Deletes job `id`'s checkpoint, if any.
  Status DropCheckpoint(const std::string& id);
  // Returns job `id`'s checkpoint, or nullopt when none is stored.
  StatusOr<std::optional<StoredCheckpoint>> LoadCheckpoint(const std::string& id);
  // Returns how many jobs of `sweep` hold a checkpoint (0 for a file before schema 3).
  StatusOr<int64_t> CheckpointCount(const std::string& sweep);
  // Records (inserts or updates) a worker.
  Status WorkerSeen(const WorkerRecord& w);
  // Records that worker `id` (seen before) was set aside, and `why`.
  Status WorkerSetAside(const std::string& id, const std::string& why);
  // Commits the open transaction, if any.
  Status Flush();
  // Commits if the open transaction is older than 100 ms or has over 5 000 statements;
  // refreshes a claimed sweep's heartbeat when due.
  Status MaybeFlush();

  // True when the file is read as an immutable snapshot (kReadOnly on a read-only file
  // system): what a writer adds later is not seen.
  bool snapshot() const;

  // --- queries (read-only; usable in either mode) ---

  // Returns the counts of `sweep`.
  StatusOr<SweepProgress> Progress(const std::string& sweep);
  // Returns how many workers were seen within `live_window_s` seconds and how many of
  // `sweep`'s jobs finished within `rate_window_s` seconds.
  StatusOr<SweepActivity> Activity(const std::string& sweep, double live_window_s,
                                   double rate_window_s);
  // Returns every cell of `sweep` (cells in first-membership order) with its final
  // performance: per job the mean train_return of its last min(window, episodes) episodes.
  StatusOr<std::vector<CellResult>> CellResults(const std::string& sweep, int64_t window = 20);
  // Returns the mean curve of `metric` of every cell of `sweep` with a done job (cells in
  // first-membership order), by the curve_stats view's SELECT: the same numbers a user's
  // sqlite3 shell gets (the standard deviations from the view too). Empty when no job is done (or,
  // for kTest, none has a test return).
  StatusOr<std::vector<CellCurve>> CellCurves(const std::string& sweep, Metric metric);
  // Returns one value per done job of `sweep` under `rule`, in membership order;
  // InvalidArgument for a rule out of range.
  StatusOr<std::vector<JobValue>> JobValues(const std::string& sweep, const ValueRule& rule);
  // Calls `row` for every curve row of every done job of `sweep`, ordered by membership
  // then episode. Stops and returns the first error `row` returns.
  Status ExportCurves(const std::string& sweep, const std::function<Status(const ExportRow&)>& row);

 private:
  struct Impl;
  explicit ResultsStore(std::unique_ptr<Impl> impl);
  // LoadSweepJobs (rebuilding jobs with `*schema_of`) or, with nullptr, LoadSweepJobStates.
  StatusOr<std::vector<StoredJob>> LoadMembers(
      const std::string& sweep,
      const std::function<const TaskSchema*(const std::string&)>* schema_of);
  std::unique_ptr<Impl> impl_;
};

}  // namespace dpw
