// Writing the SQLite results store (docs/design.md §8): creating and migrating a results
// DB, the coordinator's hot path, the counts and the sweep lifecycle. The coordinator is
// the single writer (one connection, WAL, synchronous=NORMAL, batched transactions);
// readers (results_reader.h, users' sqlite3 shells) read concurrently.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/curve.h"
#include "common/status.h"
#include "coordinator/spec/sweep_expansion.h"
#include "coordinator/store/results_reader.h"
#include "coordinator/store/store_types.h"

namespace dpw {

// A results DB file opened for writing. A ResultsWriter is a ResultsReader over the same
// connection (not a second one): its queries see what its open, uncommitted hot-path
// transaction wrote (the counts of Progress, the rows of a job), as a second connection
// could not. Not thread-safe; copying disabled.
class ResultsWriter : public ResultsReader {
 public:
  // Opens `path` read-write, creating the file and its schema when missing and migrating
  // an older schema. Errors (the file untouched): those of ResultsReader::Open for a
  // damaged, foreign or newer file (an empty file is made a results DB); IoError
  // otherwise; each naming the path.
  static StatusOr<std::unique_ptr<ResultsWriter>> Open(const std::string& path);
  // Opens `path` as Open() does, for a file that must be a results DB already (resume,
  // the lifecycle commands): NotFound "no such DB: PATH" for a missing file, Corruption
  // "PATH is empty: not a dpwsweep results DB" for an empty one.
  static StatusOr<std::unique_ptr<ResultsWriter>> OpenExisting(const std::string& path);
  // Commits the open transaction, if any.
  ~ResultsWriter() override;

  // --- sweeps and their jobs (each its own committed transaction) ---

  // Records `sweep` (state "running") if no sweep of that name exists. If one exists with
  // the same spec text, sets its state back to "running" and succeeds; with another spec,
  // InvalidArgument naming the sweep.
  Status PutSweep(const SweepRecord& sweep);
  // Sets sweep `name`'s spec text and job count (a spec that grew: the caller has checked
  // that it keeps every job; commands/sweep_command.cc). NotFound for no such sweep.
  Status UpdateSweepSpec(const std::string& name, const std::string& spec, int64_t n_jobs);
  // Gives every failed job of `sweep` fresh attempts: pending, failures 0 (attempt numbers
  // go on rising), its curve rows and checkpoint deleted, its last failure kept in
  // attempt_failures. Returns how many jobs it reset. Its own transaction.
  StatusOr<int64_t> RetryFailedJobs(const std::string& sweep);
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

  // --- the hot path: buffered in one open transaction, committed by Flush() or when
  // MaybeFlush() finds it older than 100 ms or over 5 000 statements ---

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

 private:
  explicit ResultsWriter(std::unique_ptr<Impl> impl);
  // Open (`must_exist` false) and OpenExisting.
  static StatusOr<std::unique_ptr<ResultsWriter>> OpenWritable(const std::string& path,
                                                               bool must_exist);
};

}  // namespace dpw
