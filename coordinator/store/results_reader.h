// Reading the SQLite results store (docs/design.md §8): every query of a results DB, and
// nothing that writes. Reports, the dashboard and the read-only commands open a
// ResultsReader; the coordinator's writer (results_writer.h) is one too.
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
#include "common/status.h"
#include "coordinator/spec/sweep_spec.h"
#include "coordinator/store/store_types.h"

namespace dpw {

// A sweep's row with its stored spec parsed once (ResultsReader::LoadSweep). Value type.
struct LoadedSweep {
  SweepRecord record;
  // The stored spec parsed with the task registry's lookup, or why it no longer parses
  // (ParseSweepSpec's error: a spec of a task or parameter this build does not know).
  StatusOr<SweepSpec> spec;
};

// Returns `rec` with its stored spec parsed as ResultsReader::LoadSweep does (for a record
// read by ListSweeps).
LoadedSweep ParseStoredSweep(SweepRecord rec);

// A results DB file opened for reading. Open() opens it read-only: it never writes (and
// never blocks the writer). Not thread-safe; copying disabled.
class ResultsReader {
 public:
  // Opens `path` read-only (SQLITE_OPEN_READONLY). Errors (the file untouched):
  // Corruption with SQLite's words for a damaged file ("database disk image is
  // malformed", "file is not a database"), "not a dpwsweep results DB" for another
  // application's SQLite file (application_id) or an empty one, or a schema newer than
  // this build (or older than kStoreSchemaOldestReadable); NotFound for a missing file;
  // IoError otherwise; each naming the path. Where the WAL index (-shm) can be neither
  // opened nor created (a read-only file system) and no WAL content exists, it reads the
  // file as an immutable snapshot (see snapshot()).
  static StatusOr<std::unique_ptr<ResultsReader>> Open(const std::string& path);
  // Virtual: a ResultsWriter commits its open transaction when it goes.
  virtual ~ResultsReader();
  ResultsReader(const ResultsReader&) = delete;
  ResultsReader& operator=(const ResultsReader&) = delete;

  // Returns sweep `name` with its stored spec parsed (FindTask and TaskNames of
  // envs/task_registry.h), or nullopt when no such sweep; a spec that no longer parses
  // is LoadedSweep::spec's error, the record still returned.
  StatusOr<std::optional<LoadedSweep>> LoadSweep(const std::string& name);

  // --- sweeps ---

  // Returns every sweep, oldest first.
  StatusOr<std::vector<SweepRecord>> ListSweeps();
  // Returns the sweep named `name`, or nullopt.
  StatusOr<std::optional<SweepRecord>> GetSweep(const std::string& name);

  // --- jobs of a sweep ---

  // Returns every job of `sweep` with its state, in membership insertion order. Jobs
  // are rebuilt from their stored parameters; `schema_of` gives the task's schema.
  StatusOr<std::vector<StoredJob>> LoadSweepJobs(
      const std::string& sweep,
      const std::function<const TaskSchema*(const std::string&)>& schema_of);
  // Returns the id, state, attempts, failures and error of every job of `sweep`, in
  // membership order, without rebuilding the jobs (`job` is left empty).
  StatusOr<std::vector<StoredJob>> LoadSweepJobStates(const std::string& sweep);
  // Calls `visit` with the id, state, attempts, failures, error and resume point of every
  // job of `sweep` (`job` left empty) in membership order, one at a time (nothing is held
  // per job); stops at the first error `visit` returns, and returns it.
  Status VisitSweepJobStates(const std::string& sweep,
                             const std::function<Status(const StoredJob&)>& visit);
  // Returns the failed jobs of `sweep` in membership order, at most `limit` of them, and
  // sets *total (when given) to how many there are.
  StatusOr<std::vector<FailedJob>> FailedJobs(const std::string& sweep, int64_t limit,
                                              int64_t* total = nullptr);
  // Returns the failed attempts of job `id`, oldest first (empty before schema 6).
  StatusOr<std::vector<AttemptFailure>> AttemptFailures(const std::string& id);
  // Returns job `id`'s checkpoint, or nullopt when none is stored.
  StatusOr<std::optional<StoredCheckpoint>> LoadCheckpoint(const std::string& id);
  // Returns how many jobs of `sweep` hold a checkpoint (0 for a file before schema 3).
  StatusOr<int64_t> CheckpointCount(const std::string& sweep);

  // --- progress and activity ---

  // Returns the counts of `sweep` (from schema 7 its jobs not recorded yet, fewer members
  // than the sweep's n_jobs while a new sweep is recorded, count as pending).
  StatusOr<SweepProgress> Progress(const std::string& sweep);
  // Returns the counts by state of every sweep with jobs, by name, as Progress counts
  // them (episodes_stored and cpu_seconds are left 0).
  StatusOr<std::map<std::string, SweepProgress>> ProgressOfAll();
  // Returns how many workers serving `sweep` were recorded within `live_window_s` seconds,
  // how many served it last at all (none before schema 4), and how many of its jobs
  // finished since its latest claim.
  StatusOr<SweepActivity> Activity(const std::string& sweep, double live_window_s);
  // Returns every worker that did or holds jobs of `sweep` or serves it now (serving:
  // recorded within `live_window_s`), by id; NotFound for an unknown sweep.
  StatusOr<std::vector<SweepWorker>> SweepWorkers(const std::string& sweep, double live_window_s);
  // Returns what DeleteSweep(`sweep`) would remove; NotFound for an unknown sweep.
  StatusOr<SweepFootprint> Footprint(const std::string& sweep);

  // --- jobs one at a time (the dashboard) ---

  // Returns the jobs of `sweep` in membership order (those in `state` when given), at
  // most `limit` of them.
  StatusOr<std::vector<JobListing>> ListJobs(const std::string& sweep,
                                             std::optional<JobState> state, int64_t limit);
  // Returns job `id`, or nullopt when no such job is stored.
  StatusOr<std::optional<JobDetail>> GetJob(const std::string& id);
  // Returns the stored curve rows of job `id` in episode order (empty when none).
  StatusOr<std::vector<EpisodeStats>> JobCurve(const std::string& id);

  // --- results and curves ---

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
  // Returns one value per done job of `sweep` under `rule`, in membership order;
  // InvalidArgument for a rule out of range.
  StatusOr<std::vector<JobValue>> JobValues(const std::string& sweep, const ValueRule& rule);
  // Calls `row` for every curve row of every done job of `sweep`, ordered by membership
  // then episode. Stops and returns the first error `row` returns.
  Status ExportCurves(const std::string& sweep, const std::function<Status(const ExportRow&)>& row);

  // --- the file ---

  // Returns SQLite's data_version of this connection: it changes whenever another
  // connection has committed to the DB since the last call (the dashboard's cache).
  StatusOr<int64_t> DataVersion();
  // True when the file is read as an immutable snapshot (on a read-only file
  // system): what a writer adds later is not seen.
  bool snapshot() const;

 protected:
  struct Impl;  // store_impl.h
  explicit ResultsReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;

 private:
  // LoadSweepJobs (rebuilding jobs with `*schema_of`) or, with nullptr, LoadSweepJobStates.
  StatusOr<std::vector<StoredJob>> LoadMembers(
      const std::string& sweep,
      const std::function<const TaskSchema*(const std::string&)>* schema_of);
};

}  // namespace dpw
