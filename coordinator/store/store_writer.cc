// ResultsWriter: what the coordinator writes (sweeps, memberships, the hot path).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>
#include <unordered_map>
#include <utility>

#include "common/job_id.h"
#include "coordinator/stats/student_t.h"
#include "coordinator/store/results_writer.h"
#include "coordinator/store/schema.h"
#include "coordinator/store/sqlite_handle.h"
#include "coordinator/store/store_impl.h"

namespace dpw {

using store::BindEpisode;
using store::BindParam;
using store::CanonicalJson;
using store::CurveInsertSql;
using store::Db;
using store::IsFinalSweepState;
using store::kBusyTimeoutMs;
using store::kCurveBatchRows;
using store::kMaxTransactionAge;
using store::kMaxTransactionStatements;
using store::ParseJobState;
using store::ParseParamJson;
using store::ResetOnExit;
using store::Stmt;

// --- sweeps and their jobs ---

Status ResultsWriter::PutSweep(const SweepRecord& sweep) {
  Impl& m = *impl_;
  if (sweep.name.empty()) return Status::InvalidArgument(m.path + ": sweep name is empty");
  return m.InTransaction([&]() -> Status {
    STORE_ASSIGN_OR_RETURN(q, m.db.Prepare("SELECT spec FROM sweeps WHERE name = ?1"));
    STORE_RETURN_IF_ERROR(q.BindText(1, sweep.name));
    STORE_ASSIGN_OR_RETURN(found, q.Step());
    if (found) {
      const bool same = q.Text(0) == sweep.spec;
      q.Reset();
      if (!same)
        return Status::InvalidArgument(m.path + ": sweep '" + sweep.name +
                                       "' already exists with a different spec");
      STORE_ASSIGN_OR_RETURN(
          u,
          m.db.Prepare("UPDATE sweeps SET state = 'running', finished_at = NULL WHERE name = ?1"));
      STORE_RETURN_IF_ERROR(u.BindText(1, sweep.name));
      return u.Run();
    }
    q.Reset();
    STORE_ASSIGN_OR_RETURN(
        ins, m.db.Prepare("INSERT INTO sweeps(name, task, spec, n_jobs, state, created_at) "
                          "VALUES (?1, ?2, ?3, ?4, 'running', " STORE_SQL_NOW ")"));
    STORE_RETURN_IF_ERROR(ins.BindText(1, sweep.name));
    STORE_RETURN_IF_ERROR(ins.BindText(2, sweep.task));
    STORE_RETURN_IF_ERROR(ins.BindText(3, sweep.spec));
    STORE_RETURN_IF_ERROR(ins.BindInt(4, sweep.n_jobs));
    STORE_RETURN_IF_ERROR(ins.Run());
    STORE_ASSIGN_OR_RETURN(counts,
                           m.db.Prepare("INSERT OR IGNORE INTO sweep_counts(sweep) VALUES (?1)"));
    STORE_RETURN_IF_ERROR(counts.BindText(1, sweep.name));
    return counts.Run();
  });
}

Status ResultsWriter::SetSweepState(const std::string& name, const std::string& state) {
  Impl& m = *impl_;
  if (state != "running" && !IsFinalSweepState(state))
    return Status::InvalidArgument(m.path + ": sweep state '" + state +
                                   "' is not one of running, done, failed, interrupted");
  return m.InTransaction([&]() -> Status {
    STORE_ASSIGN_OR_RETURN(
        u, m.db.Prepare("UPDATE sweeps SET state = ?2, finished_at = CASE WHEN ?2 = 'running' "
                        "THEN NULL ELSE " STORE_SQL_NOW " END WHERE name = ?1"));
    STORE_RETURN_IF_ERROR(u.BindText(1, name));
    STORE_RETURN_IF_ERROR(u.BindText(2, state));
    STORE_RETURN_IF_ERROR(u.Run());
    if (sqlite3_changes(m.db.get()) != 1)
      return Status::NotFound(m.path + ": no sweep named '" + name + "'");
    if (state != "running" && m.claimed == name) m.claimed.clear();
    return Status::Ok();
  });
}

Status ResultsWriter::ClaimSweep(const std::string& name) {
  Impl& m = *impl_;
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  Status st = m.InTransaction([&]() -> Status {
    STORE_ASSIGN_OR_RETURN(
        u, m.db.Prepare("UPDATE sweeps SET state = 'running', finished_at = NULL, "
                        "coordinator_host = ?2, coordinator_pid = ?3, heartbeat_at = " STORE_SQL_NOW
                        ", claimed_at = " STORE_SQL_NOW " WHERE name = ?1"));
    STORE_RETURN_IF_ERROR(u.BindText(1, name));
    STORE_RETURN_IF_ERROR(u.BindText(2, host));
    STORE_RETURN_IF_ERROR(u.BindInt(3, static_cast<int64_t>(getpid())));
    STORE_RETURN_IF_ERROR(u.Run());
    if (sqlite3_changes(m.db.get()) != 1)
      return Status::NotFound(m.path + ": no sweep named '" + name + "'");
    // What this run finishes is counted from here (SweepActivity::done_this_run).
    STORE_ASSIGN_OR_RETURN(
        c, m.db.Prepare("UPDATE sweep_counts SET done_at_claim = done WHERE sweep = ?1"));
    STORE_RETURN_IF_ERROR(c.BindText(1, name));
    return c.Run();
  });
  if (!st.ok()) return st;
  m.claimed = name;
  m.last_beat = std::chrono::steady_clock::now();
  return Status::Ok();
}

namespace {

// The statements that add a job row (unless its id is stored) and a membership (unless
// the job is a member already).
struct JobInserts {
  Stmt job, member;
};

StatusOr<JobInserts> PrepareJobInserts(const Db& db) {
  const auto& cols = store::ParamColumns();
  std::string sql = "INSERT INTO jobs(id, task, seed, episodes, params";
  std::string values = "VALUES (?1, ?2, ?3, ?4, ?5";
  for (size_t k = 0; k < cols.size(); ++k) {
    sql += ", " + cols[k];
    values += ", ?" + std::to_string(6 + k);
  }
  sql += ") " + values + ") ON CONFLICT(id) DO NOTHING";
  STORE_ASSIGN_OR_RETURN(job, db.Prepare(sql));
  STORE_ASSIGN_OR_RETURN(member,
                         db.Prepare("INSERT INTO sweep_jobs(sweep, job_id, position, cell) VALUES "
                                    "(?1, ?2, ?3, ?4) ON CONFLICT(sweep, job_id) DO NOTHING"));
  return JobInserts{std::move(job), std::move(member)};
}

// What the jobs of one cell share: task, episodes, parameters (the seed aside), cell.
struct CellRow {
  const Job& job;
  const std::string& params_json;
  const std::string& cell_json;
};

// What InsertJob added.
enum class Inserted { kNothing, kNewJob, kNewMember };

// Inserts job `id` with seed `seed` of cell `c` into sweep `sweep` at `*position`
// (advanced when the membership is new); says whether the job row is new (a new pending
// job of the sweep), or only the membership (a stored job joined the sweep), or neither.
StatusOr<Inserted> InsertJob(const Db& db, JobInserts& ins, const std::string& sweep,
                             const CellRow& c, const std::string& id, uint64_t seed,
                             int64_t* position) {
  const auto& cols = store::ParamColumns();
  STORE_RETURN_IF_ERROR(ins.job.BindText(1, id));
  STORE_RETURN_IF_ERROR(ins.job.BindText(2, c.job.task));
  STORE_RETURN_IF_ERROR(ins.job.BindInt(3, static_cast<int64_t>(seed)));
  STORE_RETURN_IF_ERROR(ins.job.BindInt(4, c.job.episodes));
  STORE_RETURN_IF_ERROR(ins.job.BindText(5, c.params_json));
  const auto& values = c.job.params.values();
  for (size_t k = 0; k < cols.size(); ++k) {
    const int idx = static_cast<int>(6 + k);
    auto it = values.find(cols[k]);
    STORE_RETURN_IF_ERROR(it == values.end() ? ins.job.BindNull(idx)
                                             : BindParam(ins.job, idx, it->second));
  }
  STORE_RETURN_IF_ERROR(ins.job.Run());
  const bool new_job = sqlite3_changes(db.get()) == 1;
  STORE_RETURN_IF_ERROR(ins.member.BindText(1, sweep));
  STORE_RETURN_IF_ERROR(ins.member.BindText(2, id));
  STORE_RETURN_IF_ERROR(ins.member.BindInt(3, *position));
  STORE_RETURN_IF_ERROR(ins.member.BindText(4, c.cell_json));
  STORE_RETURN_IF_ERROR(ins.member.Run());
  if (sqlite3_changes(db.get()) != 1) return Inserted::kNothing;
  ++*position;
  return new_job ? Inserted::kNewJob : Inserted::kNewMember;
}

}  // namespace

StatusOr<int64_t> ResultsReader::Impl::NextPosition(const std::string& sweep) {
  STORE_ASSIGN_OR_RETURN(
      q, db.Prepare("SELECT COALESCE(MAX(position) + 1, 0) FROM sweep_jobs WHERE sweep = ?1"));
  STORE_RETURN_IF_ERROR(q.BindText(1, sweep));
  STORE_ASSIGN_OR_RETURN(row, q.Step());
  if (!row) return Status::Internal(path + ": no next position");
  return q.Int(0);
}

Status ResultsWriter::AddSweepJobs(const std::string& sweep, const std::vector<NewJob>& jobs) {
  Impl& m = *impl_;
  return m.InTransaction([&]() -> Status {
    STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
    STORE_ASSIGN_OR_RETURN(position, m.NextPosition(sweep));
    STORE_ASSIGN_OR_RETURN(ins, PrepareJobInserts(m.db));
    int64_t new_jobs = 0;  // new pending jobs: counted once, not per row
    for (const NewJob& nj : jobs) {
      const std::string id = JobId(nj.job);
      if (nj.id != id)
        return Status::InvalidArgument(m.path + ": job " + nj.id + ": id does not match its job (" +
                                       id + ")");
      STORE_ASSIGN_OR_RETURN(params, CanonicalJson(nj.job.params.values()));
      STORE_ASSIGN_OR_RETURN(cell, CanonicalJson(nj.cell));
      STORE_ASSIGN_OR_RETURN(added, InsertJob(m.db, ins, sweep, CellRow{nj.job, params, cell}, id,
                                              nj.job.seed, &position));
      if (added == Inserted::kNewJob) ++new_jobs;
      if (added == Inserted::kNewMember) STORE_RETURN_IF_ERROR(m.CountNewMember(sweep, id));
    }
    m.count_deltas[sweep].jobs[static_cast<int>(JobState::kPending)] += new_jobs;
    return Status::Ok();
  });
}

Status ResultsReader::Impl::AddMembers(const std::string& sweep, const SweepExpansion& jobs,
                                       const std::vector<uint64_t>& indexes, bool append,
                                       std::vector<NewMember>* added) {
  STORE_RETURN_IF_ERROR(RequireSweep(sweep));
  int64_t position = 0;
  if (append) {
    auto next = NextPosition(sweep);
    if (!next.ok()) return next.status();
    position = *next;
  }
  STORE_ASSIGN_OR_RETURN(ins, PrepareJobInserts(db));
  int64_t new_jobs = 0;  // new pending jobs: counted once, not per row
  std::string params, cell;
  uint64_t loaded = UINT64_MAX;  // the cell `params` and `cell` are of
  for (const uint64_t i : indexes) {
    const uint64_t c = i / jobs.seeds();
    const Job& job = jobs.CellJob(c);
    if (c != loaded) {
      STORE_ASSIGN_OR_RETURN(p, CanonicalJson(job.params.values()));
      STORE_ASSIGN_OR_RETURN(k, CanonicalJson(jobs.Cell(c)));
      params = std::move(p);
      cell = std::move(k);
      loaded = c;
    }
    const uint64_t seed = jobs.SeedOf(i);
    const std::string id = jobs.CellIds(c).Id(seed);
    if (!append) position = static_cast<int64_t>(i);
    STORE_ASSIGN_OR_RETURN(
        what, InsertJob(db, ins, sweep, CellRow{job, params, cell}, id, seed, &position));
    if (what == Inserted::kNothing) continue;
    NewMember nm;
    nm.index = i;
    nm.stored.id = id;
    if (what == Inserted::kNewJob) {
      ++new_jobs;
    } else {
      STORE_RETURN_IF_ERROR(CountNewMember(sweep, id));
      if (added) {
        STORE_ASSIGN_OR_RETURN(stored, StoredState(id));
        nm.stored = std::move(stored);
      }
    }
    if (added) added->push_back(std::move(nm));
  }
  count_deltas[sweep].jobs[static_cast<int>(JobState::kPending)] += new_jobs;
  return Status::Ok();
}

Status ResultsWriter::AddSweepJobs(const std::string& sweep, const SweepExpansion& jobs) {
  std::vector<uint64_t> all(jobs.size());
  std::iota(all.begin(), all.end(), uint64_t{0});
  return impl_->InTransaction(
      [&]() { return impl_->AddMembers(sweep, jobs, all, /*append=*/true, nullptr); });
}

Status ResultsWriter::AddSweepJobsAt(const std::string& sweep, const SweepExpansion& jobs,
                                     const std::vector<uint64_t>& indexes,
                                     std::vector<NewMember>* added) {
  Impl& m = *impl_;
  for (size_t k = 0; k < indexes.size(); ++k) {
    if (indexes[k] >= jobs.size() || (k > 0 && indexes[k] <= indexes[k - 1]))
      return Status::InvalidArgument(m.path + ": job index " + std::to_string(indexes[k]) +
                                     " is out of order or beyond the " +
                                     std::to_string(jobs.size()) + " jobs of the expansion");
  }
  if (added) added->clear();
  return m.InTransaction(
      [&]() { return m.AddMembers(sweep, jobs, indexes, /*append=*/false, added); });
}

// --- the hot path ---

Status ResultsWriter::JobAssigned(const std::string& id, int64_t attempt, const std::string& worker,
                                  int64_t keep_below) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.Begin());
  STORE_RETURN_IF_ERROR(m.CountState(id, JobState::kRunning));
  m.touched.at(id).worker = worker;
  STORE_RETURN_IF_ERROR(m.job_assigned.BindText(1, id));
  STORE_RETURN_IF_ERROR(m.job_assigned.BindInt(2, attempt));
  STORE_RETURN_IF_ERROR(m.job_assigned.BindText(3, worker));
  STORE_RETURN_IF_ERROR(m.UpdateJob(m.job_assigned, id));
  // Rows are only ever stored after their attempt's assignment was recorded (in the same
  // or an earlier transaction), so a first attempt has none to delete.
  return attempt > 1 ? m.DeleteCurve(id, keep_below) : Status::Ok();
}

Status ResultsWriter::AppendCurve(const std::string& id, const EpisodeStats* rows, size_t n) {
  Impl& m = *impl_;
  if (n == 0) return Status::Ok();
  STORE_RETURN_IF_ERROR(m.Begin());
  auto it = m.keys.find(id);
  if (it == m.keys.end()) {
    if (m.keys.size() > 100000) m.keys.clear();  // bounded: finished jobs' keys go
    STORE_RETURN_IF_ERROR(m.job_key.BindText(1, id));
    STORE_ASSIGN_OR_RETURN(found, m.job_key.Step());
    if (!found) {
      m.job_key.Reset();
      return Status::NotFound(m.path + ": job " + id + ": not stored");
    }
    it = m.keys.emplace(id, m.job_key.Int(0)).first;
    m.job_key.Reset();
  }
  const int64_t key = it->second;
  size_t i = 0;
  for (; i + kCurveBatchRows <= n; i += kCurveBatchRows) {
    Stmt& s = m.curve_batch;
    STORE_RETURN_IF_ERROR(s.BindInt(1, key));
    for (size_t r = 0; r < kCurveBatchRows; ++r)
      STORE_RETURN_IF_ERROR(BindEpisode(s, static_cast<int>(2 + 6 * r), rows[i + r]));
    Status st = s.Run();
    m.Counted();
    if (!st.ok()) return st;
  }
  for (; i < n; ++i) {
    Stmt& s = m.curve_one;
    STORE_RETURN_IF_ERROR(s.BindInt(1, key));
    STORE_RETURN_IF_ERROR(BindEpisode(s, 2, rows[i]));
    Status st = s.Run();
    m.Counted();
    if (!st.ok()) return st;
  }
  return m.CountEpisodes(id, static_cast<int64_t>(n));
}

Status ResultsWriter::JobDone(const std::string& id, uint64_t digest, double cpu_seconds) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.Begin());
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016" PRIx64, digest);
  STORE_RETURN_IF_ERROR(m.CountState(id, JobState::kDone, cpu_seconds));
  STORE_RETURN_IF_ERROR(m.job_done.BindText(1, id));
  STORE_RETURN_IF_ERROR(m.job_done.BindText(2, hex));
  STORE_RETURN_IF_ERROR(m.job_done.BindDouble(3, cpu_seconds));
  STORE_RETURN_IF_ERROR(m.UpdateJob(m.job_done, id));
  return m.DeleteCheckpoint(id);  // a done job resumes from nothing
}

Status ResultsWriter::JobRetry(const std::string& id, int64_t failures, const std::string& error,
                               int64_t keep_below) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.Begin());
  STORE_RETURN_IF_ERROR(m.RecordFailure(id, failures, error));
  STORE_RETURN_IF_ERROR(m.CountState(id, JobState::kPending));
  m.touched.at(id).worker.clear();
  STORE_RETURN_IF_ERROR(m.job_retry.BindText(1, id));
  STORE_RETURN_IF_ERROR(m.job_retry.BindInt(2, failures));
  STORE_RETURN_IF_ERROR(m.job_retry.BindText(3, error));
  STORE_RETURN_IF_ERROR(m.UpdateJob(m.job_retry, id));
  return m.DeleteCurve(id, keep_below);
}

Status ResultsWriter::JobFailed(const std::string& id, int64_t failures, const std::string& error,
                                int64_t keep_below) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.Begin());
  STORE_RETURN_IF_ERROR(m.RecordFailure(id, failures, error));
  STORE_RETURN_IF_ERROR(m.CountState(id, JobState::kFailed));
  STORE_RETURN_IF_ERROR(m.job_failed.BindText(1, id));
  STORE_RETURN_IF_ERROR(m.job_failed.BindInt(2, failures));
  STORE_RETURN_IF_ERROR(m.job_failed.BindText(3, error));
  STORE_RETURN_IF_ERROR(m.UpdateJob(m.job_failed, id));
  return m.DeleteCurve(id, keep_below);  // the last attempt's rows were never verified
}

Status ResultsWriter::SaveCheckpoint(const std::string& id, int64_t next_episode,
                                     uint64_t digest_state, const std::vector<uint8_t>& record) {
  Impl& m = *impl_;
  if (next_episode <= 0)
    return Status::InvalidArgument("job " + id + ": a checkpoint at episode " +
                                   std::to_string(next_episode));
  STORE_RETURN_IF_ERROR(m.Begin());
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016" PRIx64, digest_state);
  Stmt& s = m.save_checkpoint;
  STORE_RETURN_IF_ERROR(s.BindText(1, id));
  STORE_RETURN_IF_ERROR(s.BindInt(2, next_episode));
  STORE_RETURN_IF_ERROR(s.BindText(3, hex));
  STORE_RETURN_IF_ERROR(s.BindBlob(4, record.data(), record.size()));
  Status st = s.Run();
  m.Counted();
  return st;
}

Status ResultsWriter::DropCheckpoint(const std::string& id) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.Begin());
  return m.DeleteCheckpoint(id);
}

Status ResultsWriter::WorkerSeen(const WorkerRecord& w) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.Begin());
  Stmt& s = m.worker_seen;
  STORE_RETURN_IF_ERROR(s.BindText(1, w.id));
  STORE_RETURN_IF_ERROR(s.BindText(2, w.host));
  STORE_RETURN_IF_ERROR(s.BindInt(3, w.pid));
  STORE_RETURN_IF_ERROR(s.BindInt(4, w.slots));
  STORE_RETURN_IF_ERROR(s.BindText(5, w.version));
  STORE_RETURN_IF_ERROR(w.sweep.empty() ? s.BindNull(6) : s.BindText(6, w.sweep));
  Status st = s.Run();
  m.Counted();
  return st;
}

Status ResultsWriter::WorkerJobsDone(const std::string& id, int64_t n) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.Begin());
  Stmt& s = m.worker_jobs_done;
  STORE_RETURN_IF_ERROR(s.BindText(1, id));
  STORE_RETURN_IF_ERROR(s.BindInt(2, n));
  Status st = s.Run();
  m.Counted();
  return st;
}

Status ResultsWriter::WorkerLeft(const std::string& id) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.Begin());
  Stmt& s = m.worker_left;
  STORE_RETURN_IF_ERROR(s.BindText(1, id));
  Status st = s.Run();
  m.Counted();
  return st;
}

Status ResultsWriter::JobStarted(const std::string& id) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.Begin());
  STORE_RETURN_IF_ERROR(m.job_started.BindText(1, id));
  return m.UpdateJob(m.job_started, id);
}

Status ResultsWriter::WorkerSetAside(const std::string& id, const std::string& why) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.Begin());
  Stmt& s = m.worker_set_aside;
  STORE_RETURN_IF_ERROR(s.BindText(1, id));
  STORE_RETURN_IF_ERROR(s.BindText(2, why));
  Status st = s.Run();
  m.Counted();
  return st;
}

Status ResultsWriter::Flush() { return impl_->Commit(); }

Status ResultsWriter::MaybeFlush() {
  Impl& m = *impl_;
  if (!m.claimed.empty()) {
    const auto now = std::chrono::steady_clock::now();
    if (now - m.last_beat >= std::chrono::duration<double>(kCoordinatorHeartbeatS))
      STORE_RETURN_IF_ERROR(m.Beat());
  }
  if (!m.in_txn) return Status::Ok();
  if (m.txn_statements > kMaxTransactionStatements ||
      std::chrono::steady_clock::now() - m.txn_start >= kMaxTransactionAge)
    return m.Commit();
  return Status::Ok();
}

}  // namespace dpw
