// ResultsWriter: failed jobs — the record of each failed attempt, fresh attempts for them
// (--retry-failed) — and a sweep's spec when it grows. The lists of failures that reports
// read are in store_failures.cc.
#include <string>
#include <vector>

#include "coordinator/store/results_writer.h"
#include "coordinator/store/schema.h"
#include "coordinator/store/sqlite_handle.h"
#include "coordinator/store/store_impl.h"

namespace dpw {

// The failed members of sweep ?1, as a subquery of job keys.
#define FAILED_MEMBER_KEYS                                                                   \
  "(SELECT j.key FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id WHERE sj.sweep = " \
  "?1 AND j.state = 'failed')"

Status ResultsReader::Impl::RecordFailure(const std::string& id, int64_t failures,
                                          const std::string& error) {
  STORE_RETURN_IF_ERROR(record_failure.BindText(1, id));
  STORE_RETURN_IF_ERROR(record_failure.BindInt(2, failures));
  STORE_RETURN_IF_ERROR(record_failure.BindText(3, error));
  Status st = record_failure.Run();
  Counted();
  return st;
}

Status ResultsWriter::UpdateSweepSpec(const std::string& name, const std::string& spec,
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

StatusOr<int64_t> ResultsWriter::RetryFailedJobs(const std::string& sweep) {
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

}  // namespace dpw
