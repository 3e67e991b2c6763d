// Internals of ResultsReader and ResultsWriter shared by their source files: store_open.cc
// (opening, migration, transactions), the writer's (store_writer.cc, store_counts.cc,
// store_retry.cc, store_lifecycle.cc) and the reader's (store_reader.cc, store_jobs.cc,
// store_curves.cc, store_failures.cc, store_activity.cc, store_load_sweep.cc). Not for
// use outside coordinator/store.
#pragma once

#include <chrono>
#include <map>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "coordinator/spec/sweep_expansion.h"
#include "coordinator/store/results_reader.h"
#include "coordinator/store/sqlite_handle.h"

// SQL of the current time as ISO-8601 UTC with milliseconds.
#define STORE_SQL_NOW "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')"

#define STORE_RETURN_IF_ERROR(expr) \
  do {                              \
    ::dpw::Status _st = (expr);     \
    if (!_st.ok()) return _st;      \
  } while (0)

#define STORE_ASSIGN_OR_RETURN(lhs, expr)       \
  auto lhs##_or = (expr);                       \
  if (!lhs##_or.ok()) return lhs##_or.status(); \
  auto lhs = std::move(lhs##_or).value()

namespace dpw {
namespace store {

// Rows per multi-row curve INSERT; the remainder goes row by row.
inline constexpr size_t kCurveBatchRows = 100;
// MaybeFlush() commits a transaction older than this or with more statements.
inline constexpr auto kMaxTransactionAge = std::chrono::milliseconds(100);
inline constexpr int64_t kMaxTransactionStatements = 5000;
inline constexpr int kBusyTimeoutMs = 5000;
// The jobs of sweep ?1 that no other sweep holds (SQL condition on sweep_jobs AS sj).
inline constexpr char kOwnMember[] =
    "NOT EXISTS (SELECT 1 FROM sweep_jobs AS o WHERE o.job_id = sj.job_id AND o.sweep <> ?1)";

// True for a sweep state that ends a run ("done", "failed", "interrupted").
bool IsFinalSweepState(const std::string& s);
// Sets `*out` from a stored job state; false when `s` is none.
bool ParseJobState(const std::string& s, JobState* out);
// Returns `values` as a canonical JSON object: keys sorted, integers as integers, reals
// in their shortest round-trip form, no whitespace.
StatusOr<std::string> CanonicalJson(const std::map<std::string, ParamValue>& values);
// Parses a JSON object of parameter values; Corruption naming `what` when malformed.
StatusOr<std::map<std::string, ParamValue>> ParseParamJson(const std::string& text,
                                                           const std::string& what);
// Binds `v` to parameter `i` of `s` as an integer, real or text.
Status BindParam(Stmt& s, int i, const ParamValue& v);
// Returns the INSERT of `rows` curve rows.
std::string CurveInsertSql(size_t rows);
// Binds episode `e` to the 7 parameters of `s` from `base`.
Status BindEpisode(Stmt& s, int base, const EpisodeStats& e);

}  // namespace store

struct ResultsReader::Impl {
  store::Db db;           // first: destroyed after every statement below
  bool writable = false;  // opened by ResultsWriter
  std::string path;
  bool snapshot = false;  // opened immutable
  int version = 0;        // the file's schema version

  // The sweep this process claimed (ClaimSweep), and when its heartbeat was last written.
  std::string claimed;
  std::chrono::steady_clock::time_point last_beat;
  store::Stmt beat;

  // The open hot-path transaction.
  bool in_txn = false;
  std::chrono::steady_clock::time_point txn_start;
  int64_t txn_statements = 0;

  // Cached statements (a writer's).
  store::Stmt begin, commit, rollback;
  store::Stmt job_assigned, delete_curve, job_key, curve_one, curve_batch, job_done, job_retry,
      job_failed, worker_seen, worker_set_aside, save_checkpoint, drop_checkpoint;
  store::Stmt job_started, worker_jobs_done, worker_left;  // schema 4
  // Records a failed attempt of a job (schema v6; RecordFailure, store_retry.cc).
  store::Stmt record_failure;
  // Integer keys of the jobs whose curves were appended lately (id → jobs.key).
  std::unordered_map<std::string, int64_t> keys;

  // --- schema 7: the sweeps' counts, kept by the writer (store_counts.cc) ---
  // What this transaction changed in one sweep's counts: jobs by JobState, the CPU
  // seconds of its done jobs, its stored curve rows.
  struct CountDelta {
    int64_t jobs[4] = {0, 0, 0, 0};
    double cpu_seconds = 0.0;
    int64_t episodes = 0;
  };
  // A job as this transaction last saw it (read once per transaction: another process
  // may write between transactions, never within one).
  struct TouchedJob {
    JobState state = JobState::kPending;
    double cpu_seconds = 0.0;  // as stored (counted while done)
    std::string worker;        // its current or last attempt's ("" when none)
    std::vector<std::string> sweeps;
  };
  std::map<std::string, CountDelta> count_deltas;                      // by sweep
  std::map<std::pair<std::string, std::string>, int64_t> worker_done;  // (sweep, worker) → Δ
  std::unordered_map<std::string, TouchedJob> touched;                 // by job id
  store::Stmt touch_job, touch_sweeps, counts_add, worker_done_add;
  // Returns job `id` as this transaction sees it (NotFound "job ID: not stored").
  StatusOr<TouchedJob*> Touch(const std::string& id);
  // Counts job `id` moving to state `to` (done: with `cpu_seconds`) in each of its sweeps.
  Status CountState(const std::string& id, JobState to, double cpu_seconds = 0.0);
  // Counts `delta` curve rows of job `id` in each of its sweeps.
  Status CountEpisodes(const std::string& id, int64_t delta);
  // Adds the job `id`, already stored, that just became a member of `sweep` to its counts.
  Status CountNewMember(const std::string& sweep, const std::string& id);
  // Adds to `*p`, the committed job counts of `sweep`, what this transaction counted
  // (a writer sees its own changes) and, as pending, the jobs of its `n_jobs` not
  // recorded yet (a new sweep is recorded while it runs).
  void AddUnwrittenCounts(const std::string& sweep, int64_t n_jobs, SweepProgress* p) const;
  // Writes the counted changes into the open transaction (before COMMIT) and forgets them.
  Status WriteCounts();
  // Forgets what this transaction counted (a new transaction, or a rollback).
  void ForgetCounts();

  // Prepare the transaction statements, and (once the schema exists) the hot path's.
  Status PrepareTransactions();
  Status PrepareHotPath();
  Status RequireWritable() const;
  Status Begin();
  Status Commit();
  void Rollback();
  // Notes that a hot-path statement ran (or failed: the transaction may be gone).
  void Counted() {
    ++txn_statements;
    if (in_txn && db.autocommit()) in_txn = false;
  }
  // Runs `body` in its own write transaction (after committing the hot-path one).
  template <typename F>
  Status InTransaction(F&& body);
  // Runs a single-row UPDATE of job `id` inside the hot-path transaction.
  Status UpdateJob(store::Stmt& s, const std::string& id);
  // Deletes job `id`'s rows of episodes ≥ `from`; with `from` 0 also its checkpoint.
  Status DeleteCurve(const std::string& id, int64_t from = 0);
  Status DeleteCheckpoint(const std::string& id);
  // Refreshes the claimed sweep's heartbeat in the open transaction (one of its own when
  // none is open).
  Status Beat();
  // In the hot-path transaction: records the current attempt of job `id` as failed with
  // `error` in attempt_failures when `failures` exceeds the stored count.
  Status RecordFailure(const std::string& id, int64_t failures, const std::string& error);
  // Returns NotFound unless sweep `name` exists.
  Status RequireSweep(const std::string& name);
  // Returns job `id`'s state, attempts, failures, error and resume point (`job` empty);
  // NotFound "job ID: not stored".
  StatusOr<StoredJob> StoredState(const std::string& id);
  // Inside a write transaction: adds the jobs of `jobs` at `indexes` to sweep `sweep`
  // (job rows unless stored, memberships unless members), at positions after its last
  // member when `append`, else at their indexes; counts them, and appends the jobs that
  // became members to `*added` when given.
  Status AddMembers(const std::string& sweep, const SweepExpansion& jobs,
                    const std::vector<uint64_t>& indexes, bool append,
                    std::vector<NewMember>* added);
  // Returns the position the next new member of sweep `sweep` takes.
  StatusOr<int64_t> NextPosition(const std::string& sweep);
  // Returns the tags of sweep `name` (of every sweep when empty), sorted, by sweep; none
  // before schema 4.
  StatusOr<std::map<std::string, std::vector<std::string>>> TagsOf(const std::string& name);
};

template <typename F>
Status ResultsReader::Impl::InTransaction(F&& body) {
  STORE_RETURN_IF_ERROR(RequireWritable());
  STORE_RETURN_IF_ERROR(Commit());
  STORE_RETURN_IF_ERROR(Begin());
  Status st = body();
  if (st.ok()) st = Commit();
  if (!st.ok()) Rollback();
  return st;
}

}  // namespace dpw
