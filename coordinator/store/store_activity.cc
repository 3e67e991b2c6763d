// ResultsReader: what `list`, `status` and `delete` read about sweeps and their workers
// (tags, counts of every sweep, the latest run's activity, the workers, a footprint;
// schema 4).
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "coordinator/store/results_reader.h"
#include "coordinator/store/sqlite_handle.h"
#include "coordinator/store/store_impl.h"

namespace dpw {

using store::kOwnMember;

namespace {

// Returns "-S seconds" for strftime's modifier.
std::string SecondsAgo(double s) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "-%.3f seconds", s);
  return buf;
}

}  // namespace

StatusOr<std::map<std::string, std::vector<std::string>>> ResultsReader::Impl::TagsOf(
    const std::string& name) {
  std::map<std::string, std::vector<std::string>> out;
  if (version < 4) return out;
  STORE_ASSIGN_OR_RETURN(
      s,
      db.Prepare(name.empty() ? "SELECT sweep, tag FROM sweep_tags ORDER BY sweep, tag"
                              : "SELECT sweep, tag FROM sweep_tags WHERE sweep = ?1 ORDER BY tag"));
  if (!name.empty()) STORE_RETURN_IF_ERROR(s.BindText(1, name));
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, s.Step());
    if (!row) break;
    out[s.Text(0)].push_back(s.Text(1));
  }
  return out;
}

StatusOr<SweepFootprint> ResultsReader::Footprint(const std::string& sweep) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
  STORE_ASSIGN_OR_RETURN(
      s, m.db.Prepare(std::string("SELECT count(*), COALESCE(SUM(own), 0), COALESCE(SUM(CASE WHEN "
                                  "own THEN (SELECT count(*) FROM curve_rows AS c WHERE c.job = "
                                  "j.key) END), 0) FROM (SELECT sj.job_id AS job_id, ") +
                      kOwnMember +
                      " AS own FROM sweep_jobs AS sj WHERE sj.sweep = ?1) AS x JOIN jobs AS j ON "
                      "j.id = x.job_id"));
  STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
  STORE_ASSIGN_OR_RETURN(row, s.Step());
  if (!row) return Status::Internal(m.path + ": footprint: no row");
  SweepFootprint f;
  f.jobs = s.Int(0);
  f.own_jobs = s.Int(1);
  f.curve_rows = s.Int(2);
  return f;
}

StatusOr<std::map<std::string, SweepProgress>> ResultsReader::ProgressOfAll() {
  Impl& m = *impl_;
  STORE_ASSIGN_OR_RETURN(
      s, m.db.Prepare(m.version >= 7
                          ? "SELECT c.sweep, c.pending, c.running, c.done, c.failed, w.n_jobs FROM "
                            "sweep_counts AS c JOIN sweeps AS w ON w.name = c.sweep WHERE "
                            "c.pending + c.running + c.done + c.failed > 0 OR w.n_jobs > 0"
                          : "SELECT sj.sweep, SUM(j.state = 'pending'), SUM(j.state = 'running'), "
                            "SUM(j.state = 'done'), SUM(j.state = 'failed') FROM sweep_jobs AS sj "
                            "JOIN jobs AS j ON j.id = sj.job_id GROUP BY sj.sweep"));
  std::map<std::string, SweepProgress> out;
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, s.Step());
    if (!row) break;
    const std::string sweep = s.Text(0);
    SweepProgress& p = out[sweep];
    p.pending = s.Int(1);
    p.running = s.Int(2);
    p.done = s.Int(3);
    p.failed = s.Int(4);
    if (m.version >= 7) m.AddUnwrittenCounts(sweep, s.Int(5), &p);
  }
  return out;
}

StatusOr<SweepActivity> ResultsReader::Activity(const std::string& sweep, double live_window_s) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
  SweepActivity a;
  if (m.version < 4) return a;  // no record of whom workers serve, nor of runs
  STORE_ASSIGN_OR_RETURN(
      s,
      m.db.Prepare("SELECT (SELECT count(*) FROM workers WHERE sweep = ?1 AND last_seen >= "
                   "strftime('%Y-%m-%dT%H:%M:%fZ', 'now', ?2)), "
                   "(SELECT count(*) FROM workers WHERE sweep = ?1 AND last_seen >= "
                   "strftime('%Y-%m-%dT%H:%M:%fZ', 'now', ?2) AND set_aside IS NOT NULL), "
                   "(SELECT count(*) FROM workers WHERE sweep = ?1), "
                   "(SELECT count(*) FROM workers WHERE sweep = ?1 AND set_aside IS NOT NULL), " +
                   std::string(m.version >= 7
                                   ? "(SELECT done - done_at_claim FROM sweep_counts WHERE "
                                     "sweep = ?1)"
                                   : "(SELECT count(*) FROM sweep_jobs AS sj JOIN jobs AS j ON "
                                     "j.id = sj.job_id WHERE sj.sweep = ?1 AND j.state = 'done' "
                                     "AND j.finished_at >= (SELECT claimed_at FROM sweeps WHERE "
                                     "name = ?1))")));
  STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
  STORE_RETURN_IF_ERROR(s.BindText(2, SecondsAgo(live_window_s)));
  STORE_ASSIGN_OR_RETURN(row, s.Step());
  if (!row) return Status::Internal(m.path + ": activity: no row");
  a.live_workers = s.Int(0);
  a.live_set_aside = s.Int(1);
  a.run_workers = s.Int(2);
  a.set_aside = s.Int(3);
  a.done_this_run = s.Int(4);
  return a;
}

StatusOr<std::vector<SweepWorker>> ResultsReader::SweepWorkers(const std::string& sweep,
                                                               double live_window_s) {
  // Seconds since the worker was last recorded, by this host's clock (NULL: never).
  static const std::string kLastSeenAge = "(julianday('now') - julianday(w.last_seen)) * 86400.0";
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
  const bool v4 = m.version >= 4;
  const std::string live =
      v4 ? "COALESCE(w.sweep = ?1 AND w.last_seen >= strftime('%Y-%m-%dT%H:%M:%fZ', 'now', ?2), 0)"
         : "0";
  const std::string aside = m.version >= 2 ? "COALESCE(w.set_aside IS NOT NULL, 0)" : "0";
  // Per worker: done, held and started jobs of the sweep. Schema 7 keeps the done ones
  // counted and finds the held ones from the running jobs (CROSS JOIN: through the state
  // index, never a scan of the sweep's members).
  const std::string per =
      m.version >= 7
          ? "SELECT id, SUM(done) AS done, SUM(held) AS held, SUM(started) AS started FROM ("
            "SELECT worker AS id, done, 0 AS held, 0 AS started FROM sweep_worker_done WHERE "
            "sweep = ?1 AND done <> 0 UNION ALL SELECT j.worker, 0, 1, j.started_at IS NOT NULL "
            "FROM jobs AS j CROSS JOIN sweep_jobs AS sj WHERE j.state = 'running' AND "
            "j.worker IS NOT NULL AND sj.sweep = ?1 AND sj.job_id = j.id) GROUP BY id"
          : std::string(
                "SELECT j.worker AS id, SUM(j.state = 'done') AS done, "
                "SUM(j.state = 'running') AS held, ") +
                (v4 ? "SUM(j.state = 'running' AND j.started_at IS NOT NULL)" : "0") +
                " AS started FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id WHERE "
                "sj.sweep = ?1 AND j.worker IS NOT NULL GROUP BY j.worker";
  std::string sql =
      "WITH per AS (" + per +
      ") "
      "SELECT p.id, COALESCE(w.host, ''), COALESCE(w.slots, 0), p.done, p.held, p.started, " +
      live + ", " + aside + ", " + kLastSeenAge +
      " FROM per AS p LEFT JOIN workers AS w ON w.id = p.id";
  if (v4)
    sql += " UNION ALL SELECT w.id, COALESCE(w.host, ''), COALESCE(w.slots, 0), 0, 0, 0, " + live +
           ", " + aside + ", " + kLastSeenAge +
           " FROM workers AS w WHERE w.sweep = ?1 AND w.id NOT IN (SELECT id FROM per)";
  sql += " ORDER BY 1";
  STORE_ASSIGN_OR_RETURN(s, m.db.Prepare(sql));
  STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
  if (v4) STORE_RETURN_IF_ERROR(s.BindText(2, SecondsAgo(live_window_s)));
  std::vector<SweepWorker> out;
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, s.Step());
    if (!row) break;
    SweepWorker w;
    w.id = s.Text(0);
    w.host = s.Text(1);
    w.slots = s.Int(2);
    w.done = s.Int(3);
    w.held = s.Int(4);
    w.started = s.Int(5);
    w.serving = s.Int(6) != 0;
    w.set_aside = s.Int(7) != 0;
    w.last_seen_age_s = s.DoubleOrNan(8);
    out.push_back(std::move(w));
  }
  return out;
}

}  // namespace dpw
