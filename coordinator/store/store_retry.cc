// ResultsStore: failed jobs — the record of each failed attempt, the list of a sweep's
// failures, fresh attempts for them (--retry-failed) — and a sweep's spec when it grows.
#include <string>
#include <vector>

#include "coordinator/store/results_store.h"
#include "coordinator/store/schema.h"
#include "coordinator/store/sqlite_handle.h"
#include "coordinator/store/store_impl.h"

namespace dpw {

using store::ParseParamJson;
using store::Stmt;

// The failed members of sweep ?1, as a subquery of job keys.
#define FAILED_MEMBER_KEYS                                                                   \
  "(SELECT j.key FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id WHERE sj.sweep = " \
  "?1 AND j.state = 'failed')"

Status ResultsStore::Impl::RecordFailure(const std::string& id, int64_t failures,
                                         const std::string& error) {
  STORE_RETURN_IF_ERROR(record_failure.BindText(1, id));
  STORE_RETURN_IF_ERROR(record_failure.BindInt(2, failures));
  STORE_RETURN_IF_ERROR(record_failure.BindText(3, error));
  Status st = record_failure.Run();
  Counted();
  return st;
}

Status ResultsStore::UpdateSweepSpec(const std::string& name, const std::string& spec,
                                     int64_t n_jobs) {
  Impl& m = *impl_;
  return m.InTransaction([&]() -> Status {
    STORE_ASSIGN_OR_RETURN(
        u, m.db.Prepare("UPDATE sweeps SET spec = ?2, n_jobs = ?3 WHERE name = ?1"));
    STORE_RETURN_IF_ERROR(u.BindText(1, name));
    STORE_RETURN_IF_ERROR(u.BindText(2, spec));
    STORE_RETURN_IF_ERROR(u.BindInt(3, n_jobs));
    STORE_RETURN_IF_ERROR(u.Run());
    if (sqlite3_changes(m.db.get()) != 1)
      return Status::NotFound(m.path + ": no sweep named '" + name + "'");
    return Status::Ok();
  });
}

StatusOr<int64_t> ResultsStore::RetryFailedJobs(const std::string& sweep) {
  Impl& m = *impl_;
  int64_t reset = 0;
  Status st = m.InTransaction([&]() -> Status {
    STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
    // The sweeps whose counts change: every one holding a job about to be reset.
    std::vector<std::string> affected;
    {
      STORE_ASSIGN_OR_RETURN(
          q, m.db.Prepare("SELECT DISTINCT o.sweep FROM sweep_jobs AS o JOIN jobs AS j ON j.id = "
                          "o.job_id WHERE j.key IN " FAILED_MEMBER_KEYS));
      STORE_RETURN_IF_ERROR(q.BindText(1, sweep));
      for (;;) {
        STORE_ASSIGN_OR_RETURN(row, q.Step());
        if (!row) break;
        affected.push_back(q.Text(0));
      }
    }
    const char* steps[] = {
        // A failure recorded before schema 6 (or by a build without the table) is kept
        // from the job's own columns.
        "INSERT INTO attempt_failures(job, attempt, worker, error, at) SELECT j.key, "
        "j.attempts, j.worker, j.error, j.finished_at FROM jobs AS j WHERE j.key "
        "IN " FAILED_MEMBER_KEYS " AND j.attempts > 0 ON CONFLICT(job, attempt) DO NOTHING",
        "DELETE FROM curve_rows WHERE job IN " FAILED_MEMBER_KEYS,
        "DELETE FROM checkpoints WHERE job IN " FAILED_MEMBER_KEYS,
        "UPDATE jobs SET state = 'pending', failures = 0, error = NULL, worker = NULL, "
        "assigned_at = NULL, finished_at = NULL WHERE key IN " FAILED_MEMBER_KEYS,
    };
    for (const char* sql : steps) {
      STORE_ASSIGN_OR_RETURN(s, m.db.Prepare(sql));
      STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
      STORE_RETURN_IF_ERROR(s.Run());
      reset = sqlite3_changes(m.db.get());  // the last statement's: the jobs reset
    }
    for (const auto& a : affected) STORE_RETURN_IF_ERROR(store::RecountSweeps(m.db, &a));
    return Status::Ok();
  });
  if (!st.ok()) return st;
  m.keys.clear();
  return reset;
}

StatusOr<std::vector<FailedJob>> ResultsStore::FailedJobs(const std::string& sweep, int64_t limit,
                                                          int64_t* total) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
  std::vector<FailedJob> out;
  if (total || m.version >= 7) {
    STORE_ASSIGN_OR_RETURN(
        c, m.db.Prepare(m.version >= 7
                            ? "SELECT failed FROM sweep_counts WHERE sweep = ?1"
                            : "SELECT COUNT(*) FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = "
                              "sj.job_id WHERE sj.sweep = ?1 AND j.state = 'failed'"));
    STORE_RETURN_IF_ERROR(c.BindText(1, sweep));
    STORE_ASSIGN_OR_RETURN(row, c.Step());
    const int64_t n = row ? c.Int(0) : 0;
    if (total) *total = n;
    if (n == 0) return out;
  }
  // Schema 7: from the failed jobs (the state index) to the sweep's memberships, never a
  // scan of its members (CROSS JOIN keeps that order).
  STORE_ASSIGN_OR_RETURN(
      s, m.db.Prepare(m.version >= 7
                          ? "SELECT j.id, j.seed, sj.cell, j.attempts, COALESCE(j.error, '') FROM "
                            "jobs AS j CROSS JOIN sweep_jobs AS sj WHERE j.state = 'failed' AND "
                            "sj.sweep = ?1 AND sj.job_id = j.id ORDER BY sj.position LIMIT ?2"
                          : "SELECT j.id, j.seed, sj.cell, j.attempts, COALESCE(j.error, '') FROM "
                            "sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id WHERE sj.sweep = "
                            "?1 AND j.state = 'failed' ORDER BY sj.position LIMIT ?2"));
  STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
  STORE_RETURN_IF_ERROR(s.BindInt(2, limit));
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, s.Step());
    if (!row) break;
    FailedJob f;
    f.id = s.Text(0);
    f.seed = static_cast<uint64_t>(s.Int(1));
    STORE_ASSIGN_OR_RETURN(cell, ParseParamJson(s.Text(2), m.path + ": job " + f.id + ": cell"));
    f.cell = std::move(cell);
    f.attempts = s.Int(3);
    f.error = s.Text(4);
    out.push_back(std::move(f));
  }
  return out;
}

StatusOr<std::vector<AttemptFailure>> ResultsStore::AttemptFailures(const std::string& id) {
  Impl& m = *impl_;
  std::vector<AttemptFailure> out;
  if (m.version < 6) return out;
  STORE_ASSIGN_OR_RETURN(
      s, m.db.Prepare("SELECT a.attempt, COALESCE(a.worker, ''), COALESCE(a.error, ''), "
                      "COALESCE(a.at, '') FROM attempt_failures AS a JOIN jobs AS j ON j.key = "
                      "a.job WHERE j.id = ?1 ORDER BY a.attempt"));
  STORE_RETURN_IF_ERROR(s.BindText(1, id));
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, s.Step());
    if (!row) break;
    out.push_back({s.Int(0), s.Text(1), s.Text(2), s.Text(3)});
  }
  return out;
}

}  // namespace dpw
