// The SQLite results store (docs/design.md §8): the only place that knows SQL. The coordinator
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
#include "coordinator/spec/sweep_expansion.h"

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
  int64_t live_workers = 0;   // workers serving the sweep, recorded within the window
  int64_t live_set_aside = 0;  // … of which set aside (they get no work)
  int64_t run_workers = 0;    // workers that served it last (whenever recorded)
  int64_t set_aside = 0;      // … of which set aside
  int64_t done_this_run = 0;  // the sweep's jobs finished since its latest claim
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
  // Sets sweep `name`'s spec text and job count (a spec that grew: the caller has checked
  // that it keeps every job; commands/sweep_command.cc). NotFound for no such sweep.
  Status UpdateSweepSpec(const std::string& name, const std::string& spec, int64_t n_jobs);
  // Gives every failed job of `sweep` fresh attempts: pending, failures 0 (attempt numbers
  // go on rising), its curve rows and checkpoint deleted, its last failure kept in
  // attempt_failures. Returns how many jobs it reset. Its own transaction.
  StatusOr<int64_t> RetryFailedJobs(const std::string& sweep);
  // Returns the failed jobs of `sweep` in membership order, at most `limit` of them, and
  // sets *total (when given) to how many there are.
  StatusOr<std::vector<FailedJob>> FailedJobs(const std::string& sweep, int64_t limit,
                                              int64_t* total = nullptr);
  // Returns the failed attempts of job `id`, oldest first (empty before schema 6).
  StatusOr<std::vector<AttemptFailure>> AttemptFailures(const std::string& id);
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
  // Adds every job of `jobs` (a spec's expansion) to sweep `sweep` as the overload above
  // does, in one transaction, encoding each cell's parameters once.
  Status AddSweepJobs(const std::string& sweep, const SweepExpansion& jobs);
  // Adds the jobs of `jobs` at `indexes` (ascending) to sweep `sweep` the same way, each
  // at the position of its index, in one transaction of their own (committing the
  // hot-path one first), and sets `*added` (when given) to the jobs that became members,
  // in that order: new ones pending, stored ones with their state. (A sweep recorded in
  // slices of its jobs in id order writes the id-keyed indexes nearly in order.)
  Status AddSweepJobsAt(const std::string& sweep, const SweepExpansion& jobs,
                        const std::vector<uint64_t>& indexes, std::vector<NewMember>* added);
  // --- the lifecycle (schema 4; each its own committed transaction) ---

  // Sets (replaces) sweep `name`'s note; "" clears it. NotFound for an unknown sweep.
  Status SetSweepNote(const std::string& name, const std::string& note);
  // Adds `tags` to sweep `name` (those it has already are kept once). NotFound for an
  // unknown sweep.
  Status AddSweepTags(const std::string& name, const std::vector<std::string>& tags);
  // Removes `tags` from sweep `name` (absent ones are ignored). NotFound likewise.
  Status RemoveSweepTags(const std::string& name, const std::vector<std::string>& tags);
  // In one write transaction: reads sweep `name` (NotFound when none), calls `check` on
  // it (its error aborts: nothing deleted), then deletes the sweep, its tags and
  // memberships, and the jobs no other sweep holds with their curve rows and checkpoints;
  // workers serving it serve none. Returns what was removed.
  StatusOr<SweepFootprint> DeleteSweep(const std::string& name,
                                       const std::function<Status(const SweepRecord&)>& check);

  // Returns every job of `sweep` with its state, in membership insertion order. Jobs
  // are rebuilt from their stored parameters; `schema_of` gives the task's schema.
  StatusOr<std::vector<StoredJob>> LoadSweepJobs(
      const std::string& sweep, const std::function<const TaskSchema*(const std::string&)>& schema_of);

  // Returns the id, state, attempts, failures and error of every job of `sweep`, in
  // membership order, without rebuilding the jobs (`job` is left empty).
  StatusOr<std::vector<StoredJob>> LoadSweepJobStates(const std::string& sweep);
  // Calls `visit` with the id, state, attempts, failures, error and resume point of every
  // job of `sweep` (`job` left empty) in membership order, one at a time (nothing is held
  // per job); stops at the first error `visit` returns, and returns it.
  Status VisitSweepJobStates(const std::string& sweep,
                             const std::function<Status(const StoredJob&)>& visit);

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
  // When `failures` exceeds the stored count, records the attempt in attempt_failures
  // (also in JobFailed); a requeue with the same count records nothing.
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
  // Records (inserts or updates) a worker, serving `w.sweep` now; its jobs_done is kept.
  Status WorkerSeen(const WorkerRecord& w);
  // Adds `n` to the jobs done by worker `id` (a no-op for a worker never recorded).
  Status WorkerJobsDone(const std::string& id, int64_t n);
  // Records that worker `id` serves no sweep any more (it left; a sweep whose run ends
  // stays its last).
  Status WorkerLeft(const std::string& id);
  // Records that attempt `attempt`'s worker started job `id` (its first curve chunk came);
  // JobAssigned and JobRetry clear it.
  Status JobStarted(const std::string& id);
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

  // Returns the jobs of `sweep` in membership order (those in `state` when given), at
  // most `limit` of them.
  StatusOr<std::vector<JobListing>> ListJobs(const std::string& sweep,
                                             std::optional<JobState> state, int64_t limit);
  // Returns job `id`, or nullopt when no such job is stored.
  StatusOr<std::optional<JobDetail>> GetJob(const std::string& id);
  // Returns the stored curve rows of job `id` in episode order (empty when none).
  StatusOr<std::vector<EpisodeStats>> JobCurve(const std::string& id);

  // Returns the counts of `sweep` (from schema 7 its jobs not recorded yet, fewer members
  // than the sweep's n_jobs while a new sweep is recorded, count as pending).
  StatusOr<SweepProgress> Progress(const std::string& sweep);
  // Returns how many workers serving `sweep` were recorded within `live_window_s` seconds,
  // how many served it last at all (none before schema 4), and how many of its jobs
  // finished since its latest claim.
  StatusOr<SweepActivity> Activity(const std::string& sweep, double live_window_s);
  // Returns every worker that did or holds jobs of `sweep` or serves it now (serving:
  // recorded within `live_window_s`), by id; NotFound for an unknown sweep.
  StatusOr<std::vector<SweepWorker>> SweepWorkers(const std::string& sweep, double live_window_s);
  // Returns the counts by state of every sweep with jobs, by name, as Progress counts
  // them (episodes_stored and cpu_seconds are left 0).
  StatusOr<std::map<std::string, SweepProgress>> ProgressOfAll();
  // Returns what DeleteSweep(`sweep`) would remove; NotFound for an unknown sweep.
  StatusOr<SweepFootprint> Footprint(const std::string& sweep);
  // Returns every cell of `sweep` (cells in first-membership order) with its final
  // performance: per job the mean train_return of its last min(window, episodes) episodes.
  // The cell_final view's numbers (a NULL spread of one seed is 0, other NULLs NaN), by
  // the view's per-job expressions and formulas, summed in its order (by job id): equal to
  // the bit in the tests. Computed in C++ over the sweep's members and the jobs table read
  // in file order, ~5× faster than the view's SELECT on a 10^6-job sweep. InvalidArgument
  // for a window < 1, NotFound for an unknown sweep.
  StatusOr<std::vector<CellResult>> CellResults(const std::string& sweep, int64_t window = 20);
  // Returns the mean curve of `metric` of every cell of `sweep` with a done job (cells in
  // first-membership order), by the curve_stats view's SELECT: the same numbers a user's
  // sqlite3 shell gets (the standard deviations from the view too). Empty when no job is done (or,
  // for kTest, none has a test return).
  StatusOr<std::vector<CellCurve>> CellCurves(const std::string& sweep, Metric metric);
  // Returns what CellCurves returns (the curve_stats view's statistics, equal up to the
  // order of summation), computed in one pass over the done jobs' rows in key order:
  // ~10× faster on a large sweep than the view's GROUP BY.
  StatusOr<std::vector<CellCurve>> MeanCurves(const std::string& sweep, Metric metric);
  // Returns SQLite's data_version of this connection: it changes whenever another
  // connection has committed to the DB since the last call (the dashboard's cache).
  StatusOr<int64_t> DataVersion();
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
