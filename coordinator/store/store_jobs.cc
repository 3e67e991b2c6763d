// ResultsReader: jobs one at a time or listed, for the dashboard's pages.
#include <cstdlib>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "coordinator/store/results_reader.h"
#include "coordinator/store/sqlite_handle.h"
#include "coordinator/store/store_impl.h"

namespace dpw {

StatusOr<std::vector<JobListing>> ResultsReader::ListJobs(const std::string& sweep,
                                                          std::optional<JobState> state,
                                                          int64_t limit) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
  STORE_ASSIGN_OR_RETURN(
      s, m.db.Prepare("SELECT j.id, j.seed, sj.cell, j.state, j.attempts, j.failures, "
                      "COALESCE(j.worker, ''), COALESCE(j.error, ''), COALESCE(j.cpu_seconds, 0) "
                      "FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id "
                      "WHERE sj.sweep = ?1 AND (?2 IS NULL OR j.state = ?2) "
                      "ORDER BY sj.position LIMIT ?3"));
  STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
  if (state) STORE_RETURN_IF_ERROR(s.BindText(2, JobStateName(*state)));
  STORE_RETURN_IF_ERROR(s.BindInt(3, limit));
  std::vector<JobListing> out;
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, s.Step());
    if (!row) break;
    JobListing j;
    j.id = s.Text(0);
    j.seed = static_cast<uint64_t>(s.Int(1));
    STORE_ASSIGN_OR_RETURN(cell,
                           store::ParseParamJson(s.Text(2), m.path + ": job " + j.id + ": cell"));
    j.cell = std::move(cell);
    if (!store::ParseJobState(s.Text(3), &j.state))
      return Status::Corruption(m.path + ": job " + j.id + ": unknown state '" + s.Text(3) + "'");
    j.attempts = s.Int(4);
    j.failures = s.Int(5);
    j.worker = s.Text(6);
    j.error = s.Text(7);
    j.cpu_seconds = s.Double(8);
    out.push_back(std::move(j));
  }
  return out;
}

namespace {

// SQL of the columns ReadJobState reads from `from` (which names jobs AS j) and
// `checkpoints` AS c, joined from schema 3 on.
std::string JobStateSelect(int version, const std::string& from) {
  return std::string("SELECT j.id, j.state, j.attempts, j.failures, COALESCE(j.error, ''), ") +
         (version >= 3 ? "c.next_episode, c.digest_state" : "NULL, NULL") + " FROM " + from +
         (version >= 3 ? " LEFT JOIN checkpoints AS c ON c.job = j.key " : " ");
}

// Reads the row of a JobStateSelect statement into `out` (`job` left as it is).
Status ReadJobState(const std::string& path, const store::Stmt& s, StoredJob* out) {
  out->id = s.Text(0);
  if (!store::ParseJobState(s.Text(1), &out->state))
    return Status::Corruption(path + ": job " + out->id + ": unknown state '" + s.Text(1) + "'");
  out->attempts = s.Int(2);
  out->failures = s.Int(3);
  out->error = s.Text(4);
  out->resume_at = s.IsNull(5) ? 0 : s.Int(5);
  out->resume_digest = s.IsNull(6) ? 0 : std::strtoull(s.Text(6).c_str(), nullptr, 16);
  return Status::Ok();
}

}  // namespace

StatusOr<StoredJob> ResultsReader::Impl::StoredState(const std::string& id) {
  STORE_ASSIGN_OR_RETURN(s, db.Prepare(JobStateSelect(version, "jobs AS j") + "WHERE j.id = ?1"));
  STORE_RETURN_IF_ERROR(s.BindText(1, id));
  STORE_ASSIGN_OR_RETURN(row, s.Step());
  if (!row) return Status::NotFound(path + ": job " + id + ": not stored");
  StoredJob out;
  STORE_RETURN_IF_ERROR(ReadJobState(path, s, &out));
  return out;
}

Status ResultsReader::VisitSweepJobStates(const std::string& sweep,
                                          const std::function<Status(const StoredJob&)>& visit) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
  STORE_ASSIGN_OR_RETURN(
      s, m.db.Prepare(
             JobStateSelect(m.version, "sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id") +
             "WHERE sj.sweep = ?1 ORDER BY sj.position"));
  STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
  StoredJob sj;
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, s.Step());
    if (!row) break;
    STORE_RETURN_IF_ERROR(ReadJobState(m.path, s, &sj));
    STORE_RETURN_IF_ERROR(visit(sj));
  }
  return Status::Ok();
}

StatusOr<std::optional<JobDetail>> ResultsReader::GetJob(const std::string& id) {
  Impl& m = *impl_;
  STORE_ASSIGN_OR_RETURN(
      s, m.db.Prepare("SELECT id, seed, state, attempts, failures, COALESCE(worker, ''), "
                      "COALESCE(error, ''), COALESCE(cpu_seconds, 0), task, episodes, params, "
                      "COALESCE(assigned_at, ''), COALESCE(finished_at, ''), COALESCE(digest, '') "
                      "FROM jobs WHERE id = ?1"));
  STORE_RETURN_IF_ERROR(s.BindText(1, id));
  STORE_ASSIGN_OR_RETURN(row, s.Step());
  if (!row) return std::optional<JobDetail>();
  JobDetail d;
  JobListing& j = d.summary;
  j.id = s.Text(0);
  j.seed = static_cast<uint64_t>(s.Int(1));
  if (!store::ParseJobState(s.Text(2), &j.state))
    return Status::Corruption(m.path + ": job " + id + ": unknown state '" + s.Text(2) + "'");
  j.attempts = s.Int(3);
  j.failures = s.Int(4);
  j.worker = s.Text(5);
  j.error = s.Text(6);
  j.cpu_seconds = s.Double(7);
  d.task = s.Text(8);
  d.episodes = s.Int(9);
  STORE_ASSIGN_OR_RETURN(params, store::ParseParamJson(s.Text(10), m.path + ": job " + id));
  d.params = std::move(params);
  d.assigned_at = s.Text(11);
  d.finished_at = s.Text(12);
  d.digest = s.Text(13);
  STORE_ASSIGN_OR_RETURN(
      sw,
      m.db.Prepare("SELECT sj.sweep FROM sweep_jobs AS sj JOIN sweeps AS w ON w.name = sj.sweep "
                   "WHERE sj.job_id = ?1 ORDER BY w.created_at"));
  STORE_RETURN_IF_ERROR(sw.BindText(1, id));
  for (;;) {
    STORE_ASSIGN_OR_RETURN(more, sw.Step());
    if (!more) break;
    d.sweeps.push_back(sw.Text(0));
  }
  return std::optional<JobDetail>(std::move(d));
}

StatusOr<std::vector<EpisodeStats>> ResultsReader::JobCurve(const std::string& id) {
  Impl& m = *impl_;
  STORE_ASSIGN_OR_RETURN(
      s, m.db.Prepare("SELECT c.episode, c.train_return, c.test_return, c.steps, c.n_states, "
                      "c.n_actions FROM curve_rows AS c WHERE c.job = (SELECT key FROM jobs "
                      "WHERE id = ?1) ORDER BY c.episode"));
  STORE_RETURN_IF_ERROR(s.BindText(1, id));
  std::vector<EpisodeStats> out;
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, s.Step());
    if (!row) break;
    EpisodeStats e;
    e.episode = s.Int(0);
    e.train_return = s.Double(1);
    e.test_return = s.DoubleOrNan(2);
    e.steps = s.Int(3);
    e.n_states = s.Int(4);
    e.n_actions = s.Int(5);
    out.push_back(e);
  }
  return out;
}

}  // namespace dpw
