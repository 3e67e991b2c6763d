// ResultsReader: failed jobs as reports list them — a sweep's failures, and every failed
// attempt of a job (schema v6).
#include <string>
#include <vector>

#include "coordinator/store/results_reader.h"
#include "coordinator/store/sqlite_handle.h"
#include "coordinator/store/store_impl.h"

namespace dpw {

using store::ParseParamJson;

StatusOr<std::vector<FailedJob>> ResultsReader::FailedJobs(const std::string& sweep, int64_t limit,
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

StatusOr<std::vector<AttemptFailure>> ResultsReader::AttemptFailures(const std::string& id) {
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
