// ResultsWriter: the schema-7 counts of each sweep (sweep_counts, sweep_worker_done), kept by
// the writer. Every change of a job's state or curve rows is counted in C++ for each sweep
// the job belongs to, and the sums are written once per sweep at COMMIT, in the same
// transaction: the counts are exactly what a scan of the members would give, at the cost
// of one read of the job's row and memberships per job per transaction.
#include <string>
#include <utility>

#include "coordinator/store/results_reader.h"
#include "coordinator/store/sqlite_handle.h"
#include "coordinator/store/store_impl.h"

namespace dpw {

using store::ResetOnExit;

StatusOr<ResultsReader::Impl::TouchedJob*> ResultsReader::Impl::Touch(const std::string& id) {
  auto it = touched.find(id);
  if (it != touched.end()) return &it->second;
  TouchedJob t;
  {
    STORE_RETURN_IF_ERROR(touch_job.BindText(1, id));
    ResetOnExit reset(touch_job);
    STORE_ASSIGN_OR_RETURN(found, touch_job.Step());
    if (!found) return Status::NotFound(path + ": job " + id + ": not stored");
    if (!store::ParseJobState(touch_job.Text(0), &t.state))
      return Status::Corruption(path + ": job " + id + ": unknown state '" + touch_job.Text(0) +
                                "'");
    t.cpu_seconds = touch_job.Double(1);
    t.worker = touch_job.Text(2);
  }
  STORE_RETURN_IF_ERROR(touch_sweeps.BindText(1, id));
  ResetOnExit reset(touch_sweeps);
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, touch_sweeps.Step());
    if (!row) break;
    t.sweeps.push_back(touch_sweeps.Text(0));
  }
  return &touched.emplace(id, std::move(t)).first->second;
}

Status ResultsReader::Impl::CountState(const std::string& id, JobState to, double cpu_seconds) {
  STORE_ASSIGN_OR_RETURN(t, Touch(id));
  const JobState from = t->state;
  for (const std::string& sweep : t->sweeps) {
    CountDelta& d = count_deltas[sweep];
    --d.jobs[static_cast<int>(from)];
    ++d.jobs[static_cast<int>(to)];
    if (from == JobState::kDone) {
      d.cpu_seconds -= t->cpu_seconds;
      if (!t->worker.empty()) --worker_done[{sweep, t->worker}];
    }
    if (to == JobState::kDone) {
      d.cpu_seconds += cpu_seconds;
      if (!t->worker.empty()) ++worker_done[{sweep, t->worker}];
    }
  }
  t->state = to;
  if (to == JobState::kDone) t->cpu_seconds = cpu_seconds;
  return Status::Ok();
}

Status ResultsReader::Impl::CountEpisodes(const std::string& id, int64_t delta) {
  if (delta == 0) return Status::Ok();
  STORE_ASSIGN_OR_RETURN(t, Touch(id));
  for (const std::string& sweep : t->sweeps) count_deltas[sweep].episodes += delta;
  return Status::Ok();
}

Status ResultsReader::Impl::CountNewMember(const std::string& sweep, const std::string& id) {
  touched.erase(id);  // its memberships changed
  STORE_ASSIGN_OR_RETURN(t, Touch(id));
  STORE_ASSIGN_OR_RETURN(
      rows, db.Prepare("SELECT count(*) FROM curve_rows WHERE job = (SELECT key FROM jobs "
                       "WHERE id = ?1)"));
  STORE_RETURN_IF_ERROR(rows.BindText(1, id));
  STORE_ASSIGN_OR_RETURN(row, rows.Step());
  CountDelta& d = count_deltas[sweep];
  ++d.jobs[static_cast<int>(t->state)];
  d.episodes += row ? rows.Int(0) : 0;
  if (t->state == JobState::kDone) {
    d.cpu_seconds += t->cpu_seconds;
    if (!t->worker.empty()) ++worker_done[{sweep, t->worker}];
  }
  return Status::Ok();
}

void ResultsReader::Impl::AddUnwrittenCounts(const std::string& sweep, int64_t n_jobs,
                                             SweepProgress* p) const {
  if (auto d = count_deltas.find(sweep); d != count_deltas.end()) {
    p->pending += d->second.jobs[static_cast<int>(JobState::kPending)];
    p->running += d->second.jobs[static_cast<int>(JobState::kRunning)];
    p->done += d->second.jobs[static_cast<int>(JobState::kDone)];
    p->failed += d->second.jobs[static_cast<int>(JobState::kFailed)];
  }
  const int64_t members = p->pending + p->running + p->done + p->failed;
  if (n_jobs > members) p->pending += n_jobs - members;
}

Status ResultsReader::Impl::WriteCounts() {
  for (const auto& [sweep, d] : count_deltas) {
    STORE_RETURN_IF_ERROR(counts_add.BindText(1, sweep));
    for (int k = 0; k < 4; ++k) STORE_RETURN_IF_ERROR(counts_add.BindInt(2 + k, d.jobs[k]));
    STORE_RETURN_IF_ERROR(counts_add.BindDouble(6, d.cpu_seconds));
    STORE_RETURN_IF_ERROR(counts_add.BindInt(7, d.episodes));
    STORE_RETURN_IF_ERROR(counts_add.Run());
  }
  for (const auto& [key, n] : worker_done) {
    if (n == 0) continue;
    STORE_RETURN_IF_ERROR(worker_done_add.BindText(1, key.first));
    STORE_RETURN_IF_ERROR(worker_done_add.BindText(2, key.second));
    STORE_RETURN_IF_ERROR(worker_done_add.BindInt(3, n));
    STORE_RETURN_IF_ERROR(worker_done_add.Run());
  }
  ForgetCounts();
  return Status::Ok();
}

void ResultsReader::Impl::ForgetCounts() {
  count_deltas.clear();
  worker_done.clear();
  touched.clear();
}

}  // namespace dpw
