#include "coordinator/service/scheduler.h"

#include <algorithm>

#include "common/format_seconds.h"

namespace dpw {

Scheduler::Scheduler(const SchedulerOptions& options) : opt_(options) {}

namespace {

int64_t* CountOf(SchedulerCounts* c, JobPhase p) {
  switch (p) {
    case JobPhase::kPending: return &c->pending;
    case JobPhase::kQueued: return &c->queued;
    case JobPhase::kRunning: return &c->running;
    case JobPhase::kDone: return &c->done;
    case JobPhase::kFailed: return &c->failed;
  }
  return &c->pending;
}

}  // namespace

void Scheduler::SetPhase(JobEntry* job, JobPhase phase) {
  --*CountOf(&counts_, job->phase);
  job->phase = phase;
  ++*CountOf(&counts_, phase);
}

void Scheduler::AddJob(const std::string& id, int64_t episodes, JobPhase phase, int64_t attempts,
                       int64_t failures, int64_t resume_at, uint64_t resume_digest) {
  if (jobs_.count(id)) return;
  JobEntry& job = jobs_[id];
  job.episodes = episodes;
  if (resume_at > 0 && resume_at < episodes) {
    job.resume_at = resume_at;
    job.resume_digest = resume_digest;
  }
  job.attempt = attempts;
  job.failures = failures;
  job.phase = (phase == JobPhase::kDone || phase == JobPhase::kFailed) ? phase : JobPhase::kPending;
  ++*CountOf(&counts_, job.phase);
  if (job.phase == JobPhase::kPending) pending_.push_back(id);
}

void Scheduler::WorkerUp(const std::string& worker, int64_t slots) {
  workers_[worker].slots = std::max<int64_t>(0, slots);
}

void Scheduler::Detach(const std::string& id, JobEntry* job) {
  auto it = workers_.find(job->worker);
  if (it != workers_.end()) it->second.jobs.erase(id);
}

SchedulerEvent Scheduler::Fail(const std::string& id, JobEntry* job, const std::string& error,
                               bool drop_resume) {
  Detach(id, job);
  if (drop_resume) {
    job->resume_at = 0;
    job->resume_digest = 0;
  }
  SchedulerEvent ev;
  ev.job_id = id;
  ev.worker_id = job->worker;
  ev.attempt = job->attempt;
  ev.failures = ++job->failures;
  ev.error = error;
  ev.keep_below = job->resume_at;
  job->worker.clear();
  job->received = 0;
  job->digest = CurveDigest();
  if (job->failures >= opt_.max_attempts) {
    ev.kind = SchedulerEvent::Kind::kFailed;
    ev.keep_below = job->resume_at = 0;  // final: nothing resumes it
    job->resume_digest = 0;
    SetPhase(job, JobPhase::kFailed);
  } else {
    ev.kind = SchedulerEvent::Kind::kRetry;
    SetPhase(job, JobPhase::kPending);
    pending_.push_front(id);
  }
  return ev;
}

SchedulerEvent Scheduler::Requeue(const std::string& id, JobEntry* job, const std::string& why) {
  Detach(id, job);
  SchedulerEvent ev;
  ev.kind = SchedulerEvent::Kind::kRequeued;
  ev.job_id = id;
  ev.worker_id = job->worker;
  ev.attempt = job->attempt;
  ev.failures = job->failures;
  ev.error = why;
  ev.keep_below = job->resume_at;
  job->worker.clear();
  job->received = 0;
  job->digest = CurveDigest();
  SetPhase(job, JobPhase::kPending);
  pending_.push_front(id);
  return ev;
}

std::vector<SchedulerEvent> Scheduler::WorkerLost(const std::string& worker, double /*now*/) {
  std::vector<SchedulerEvent> events;
  auto it = workers_.find(worker);
  if (it == workers_.end()) return events;
  const std::set<std::string> jobs = it->second.jobs;
  for (const auto& id : jobs) {
    JobEntry& job = jobs_.at(id);
    if (job.phase == JobPhase::kRunning) {
      events.push_back(Fail(id, &job, "worker " + worker + " lost"));
    } else {
      events.push_back(Requeue(id, &job, "worker " + worker + " lost before starting it"));
    }
  }
  workers_.erase(worker);
  return events;
}

bool Scheduler::MayRun(const JobEntry& job, const std::string& worker) const {
  if (job.avoid.empty()) return true;
  auto avoids = [&](const std::string& w) {
    return std::find(job.avoid.begin(), job.avoid.end(), w) != job.avoid.end();
  };
  if (!avoids(worker)) return true;
  for (const auto& [name, w] : workers_)
    if (!w.set_aside && !avoids(name)) return false;  // someone else can take it
  return true;
}

void Scheduler::Blame(JobEntry* job, bool strike) {
  if (job->worker.empty()) return;
  if (std::find(job->avoid.begin(), job->avoid.end(), job->worker) == job->avoid.end())
    job->avoid.push_back(job->worker);
  if (!strike) return;
  auto it = workers_.find(job->worker);
  if (it == workers_.end() || it->second.set_aside) return;
  if (++it->second.strikes >= opt_.strikes_to_set_aside) {
    it->second.set_aside = true;
    set_aside_news_.emplace_back(job->worker, std::to_string(it->second.strikes) +
                                                  " attempts in a row timed out, went "
                                                  "unacknowledged or ended with a wrong curve");
  }
}

std::vector<Assignment> Scheduler::Assign(double now) {
  std::vector<Assignment> out;
  // Who may be refilled now, in workers_ order: a worker whose queue is empty (a slot is
  // about to wait), or with at least refill_batch credits free (so that assignments go
  // out several at a time).
  std::vector<char> refill;
  refill.reserve(workers_.size());
  for (const auto& [name, w] : workers_) {
    const int64_t credit = w.slots * (1 + opt_.queue_per_slot);
    const int64_t held = static_cast<int64_t>(w.jobs.size());
    refill.push_back(!w.set_aside &&
                     (held <= w.slots || credit - held >= std::min(opt_.refill_batch, credit)));
  }
  // A job that avoids a worker is passed over for it; look this far into the queue.
  constexpr size_t kLookahead = 64;
  bool progress = true;
  // Round-robin one job per worker per pass, so that workers fill evenly.
  while (progress && !pending_.empty()) {
    progress = false;
    size_t i = 0;
    for (auto& [name, w] : workers_) {
      if (pending_.empty()) break;
      if (!refill[i++]) continue;
      const int64_t credit = w.slots * (1 + opt_.queue_per_slot);
      if (static_cast<int64_t>(w.jobs.size()) >= credit) continue;
      auto pick = pending_.begin();
      size_t looked = 0;
      while (pick != pending_.end() && looked < kLookahead && !MayRun(jobs_.at(*pick), name)) {
        ++pick;
        ++looked;
      }
      if (pick == pending_.end() || looked == kLookahead) continue;
      const std::string id = *pick;
      pending_.erase(pick);
      JobEntry& job = jobs_.at(id);
      job.worker = name;
      job.attempt += 1;
      job.received = job.resume_at;
      job.digest = job.resume_at > 0 ? CurveDigest::FromState(job.resume_digest) : CurveDigest();
      job.deadline = now + opt_.job_timeout_s;
      job.acked = false;
      job.sends = 1;
      job.sent_at = now;
      SetPhase(&job, JobPhase::kQueued);
      w.jobs.insert(id);
      out.push_back({id, name, job.attempt, job.resume_at});
      progress = true;
    }
  }
  return out;
}

void Scheduler::Progress(const std::string& worker, double now) {
  auto it = workers_.find(worker);
  if (it == workers_.end()) return;
  // A worker that makes progress keeps the jobs it holds but has not started alive.
  for (const auto& id : it->second.jobs) {
    JobEntry& job = jobs_.at(id);
    if (job.phase == JobPhase::kQueued) job.deadline = now + opt_.job_timeout_s;
  }
}

Scheduler::JobEntry* Scheduler::Current(const std::string& id, int64_t attempt,
                                        ReportVerdict* verdict) {
  auto it = jobs_.find(id);
  if (it == jobs_.end()) {
    *verdict = ReportVerdict::kUnknownJob;
    return nullptr;
  }
  JobEntry& job = it->second;
  if (attempt != job.attempt ||
      (job.phase != JobPhase::kQueued && job.phase != JobPhase::kRunning)) {
    *verdict = ReportVerdict::kStale;
    return nullptr;
  }
  return &job;
}

ReportVerdict Scheduler::OnAccepted(const std::string& id, int64_t attempt,
                                    const std::string& worker, double now) {
  ReportVerdict verdict;
  JobEntry* current = Current(id, attempt, &verdict);
  if (!current) return verdict;
  JobEntry& job = *current;
  if (job.worker != worker) return ReportVerdict::kNotAssignee;
  if (!job.acked) {
    job.acked = true;
    job.deadline = now + opt_.job_timeout_s;
  }
  return ReportVerdict::kAccepted;
}

std::vector<Assignment> Scheduler::DueResends(double now, std::vector<SchedulerEvent>* events) {
  std::vector<std::string> due;
  for (const auto& [name, w] : workers_) {
    for (const auto& id : w.jobs) {
      const JobEntry& job = jobs_.at(id);
      if (job.phase == JobPhase::kQueued && !job.acked && job.sent_at + opt_.ack_timeout_s < now)
        due.push_back(id);
    }
  }
  std::vector<Assignment> out;
  for (const auto& id : due) {
    JobEntry& job = jobs_.at(id);
    if (job.sends >= opt_.max_sends) {
      Blame(&job, /*strike=*/true);
      events->push_back(Requeue(id, &job, "worker " + job.worker + " never acknowledged it"));
      continue;
    }
    ++job.sends;
    job.sent_at = now;
    out.push_back({id, job.worker, job.attempt, job.resume_at});
  }
  return out;
}

ReportVerdict Scheduler::OnChunk(const std::string& id, int64_t attempt,
                                 const std::string& worker, int64_t first,
                                 const EpisodeStats* rows, size_t n, double now) {
  ReportVerdict verdict;
  JobEntry* current = Current(id, attempt, &verdict);
  if (!current) return verdict;
  JobEntry& job = *current;
  if (job.worker != worker) return ReportVerdict::kNotAssignee;
  if (first != job.received || job.received + static_cast<int64_t>(n) > job.episodes)
    return ReportVerdict::kRejected;
  for (size_t i = 0; i < n; ++i) {
    if (rows[i].episode != first + static_cast<int64_t>(i)) return ReportVerdict::kRejected;
  }
  if (job.phase == JobPhase::kQueued) SetPhase(&job, JobPhase::kRunning);
  job.acked = true;
  for (size_t i = 0; i < n; ++i) job.digest.Add(rows[i]);
  job.received += static_cast<int64_t>(n);
  job.deadline = now + opt_.job_timeout_s;
  Progress(job.worker, now);
  return ReportVerdict::kAccepted;
}

ReportVerdict Scheduler::OnFinished(const AttemptReport& r, const std::string& worker,
                                    double now, SchedulerEvent* event) {
  if (r.kind == AttemptKind::kAccepted) return OnAccepted(r.job_id, r.attempt, worker, now);
  ReportVerdict verdict;
  JobEntry* current = Current(r.job_id, r.attempt, &verdict);
  if (!current) return verdict;
  JobEntry& job = *current;
  if (job.worker != worker) return ReportVerdict::kNotAssignee;
  const std::string& id = r.job_id;
  if (r.kind == AttemptKind::kInterrupted) {
    *event = Requeue(id, &job, r.error.empty() ? "interrupted" : r.error);
  } else if (r.kind == AttemptKind::kFailed) {
    Blame(&job, /*strike=*/false);
    *event = Fail(id, &job, r.error.empty() ? "failed" : r.error, /*drop_resume=*/true);
  } else if (r.episodes != job.episodes || job.received != job.episodes) {
    Blame(&job, /*strike=*/true);
    *event = Fail(id, &job,
                  "incomplete curve: " + std::to_string(job.received) + " of " +
                      std::to_string(job.episodes) + " episodes received, worker reported " +
                      std::to_string(r.episodes),
                  /*drop_resume=*/true);
  } else if (r.digest != job.digest.value()) {
    Blame(&job, /*strike=*/true);
    *event = Fail(id, &job, "curve digest mismatch", /*drop_resume=*/true);
  } else {
    Detach(id, &job);
    SetPhase(&job, JobPhase::kDone);
    SchedulerEvent ev;
    ev.kind = SchedulerEvent::Kind::kDone;
    ev.job_id = id;
    ev.worker_id = job.worker;
    ev.attempt = job.attempt;
    ev.failures = job.failures;
    ev.digest = r.digest;
    ev.cpu_seconds = r.cpu_seconds;
    job.worker.clear();
    job.avoid.clear();
    if (auto it = workers_.find(worker); it != workers_.end()) it->second.strikes = 0;
    *event = ev;
  }
  Progress(worker, now);
  return ReportVerdict::kAccepted;
}

std::vector<SchedulerEvent> Scheduler::CheckTimeouts(double now) {
  std::vector<SchedulerEvent> events;
  // A worker set aside keeps only what it has started; the rest goes to others.
  for (auto& [name, w] : workers_) {
    if (!w.set_aside) continue;
    const std::set<std::string> held = w.jobs;
    for (const auto& id : held) {
      JobEntry& job = jobs_.at(id);
      if (job.phase == JobPhase::kQueued)
        events.push_back(Requeue(id, &job, "worker " + name + " was set aside"));
    }
  }
  std::vector<std::string> late;
  for (const auto& [name, w] : workers_) {
    for (const auto& id : w.jobs) {
      const JobEntry& job = jobs_.at(id);
      if (job.acked && job.deadline < now) late.push_back(id);  // unacked: DueResends
    }
  }
  for (const auto& id : late) {
    JobEntry& job = jobs_.at(id);
    const bool started = job.phase == JobPhase::kRunning;
    Blame(&job, /*strike=*/true);
    events.push_back(Fail(id, &job,
                          std::string(started ? "no progress" : "not started") + " for " +
                              FormatSeconds(opt_.job_timeout_s) + " (job timeout)"));
  }
  return events;
}

ReportVerdict Scheduler::OnCheckpoint(const std::string& id, int64_t attempt,
                                      const std::string& worker, int64_t next_episode) {
  ReportVerdict verdict;
  JobEntry* current = Current(id, attempt, &verdict);
  if (!current) return verdict;
  JobEntry& job = *current;
  if (job.worker != worker) return ReportVerdict::kNotAssignee;
  if (next_episode != job.received || next_episode <= 0 || next_episode >= job.episodes)
    return ReportVerdict::kRejected;
  job.resume_at = next_episode;
  job.resume_digest = job.digest.value();
  return ReportVerdict::kAccepted;
}

int64_t Scheduler::resume_at(const std::string& id) const {
  auto it = jobs_.find(id);
  return it == jobs_.end() ? 0 : it->second.resume_at;
}

uint64_t Scheduler::resume_digest(const std::string& id) const {
  auto it = jobs_.find(id);
  return it == jobs_.end() ? 0 : it->second.resume_digest;
}

JobPhase Scheduler::phase(const std::string& id) const {
  auto it = jobs_.find(id);
  return it == jobs_.end() ? JobPhase::kPending : it->second.phase;
}

int64_t Scheduler::attempt(const std::string& id) const {
  auto it = jobs_.find(id);
  return it == jobs_.end() ? 0 : it->second.attempt;
}

int64_t Scheduler::failures(const std::string& id) const {
  auto it = jobs_.find(id);
  return it == jobs_.end() ? 0 : it->second.failures;
}

std::vector<std::string> Scheduler::Outstanding() const {
  std::vector<std::string> out;
  for (const auto& [name, w] : workers_) out.insert(out.end(), w.jobs.begin(), w.jobs.end());
  return out;
}

int64_t Scheduler::live_slots() const {
  int64_t s = 0;
  for (const auto& [name, w] : workers_)
    if (!w.set_aside) s += w.slots;
  return s;
}

int64_t Scheduler::set_aside_workers() const {
  int64_t n = 0;
  for (const auto& [name, w] : workers_) n += w.set_aside;
  return n;
}

bool Scheduler::set_aside(const std::string& worker) const {
  auto it = workers_.find(worker);
  return it != workers_.end() && it->second.set_aside;
}

std::vector<std::pair<std::string, std::string>> Scheduler::TakeSetAside() {
  std::vector<std::pair<std::string, std::string>> out;
  out.swap(set_aside_news_);
  return out;
}

std::vector<std::string> Scheduler::JobsOn(const std::string& worker) const {
  auto it = workers_.find(worker);
  if (it == workers_.end()) return {};
  return {it->second.jobs.begin(), it->second.jobs.end()};
}

}  // namespace dpw
