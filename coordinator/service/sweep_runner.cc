#include "coordinator/service/sweep_runner.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <thread>
#include <unordered_map>

#include "common/attempt_report.h"
#include "common/heartbeat.h"
#include "common/job_id.h"
#include "common/rng.h"
#include "coordinator/service/dds_edge.h"
#include "coordinator/service/local_workers.h"
#include "coordinator/service/progress.h"
#include "envs/task_registry.h"

namespace dpw {
namespace {

using Clock = std::chrono::steady_clock;

JobPhase PhaseOf(JobState s) {
  switch (s) {
    case JobState::kDone:
      return JobPhase::kDone;
    case JobState::kFailed:
      return JobPhase::kFailed;
    default:
      return JobPhase::kPending;
  }
}

}  // namespace

// The event loop's state, one per run.
class SweepRunner::Loop {
 public:
  Loop(ResultsWriter& store, const std::string& sweep, const SweepRunOptions& opt)
      : store_(store),
        sweep_(sweep),
        opt_(opt),
        scheduler_(opt.scheduler),
        progress_(opt.progress_bar, opt.quiet) {}

  Status Start() {
    if (edge_) return Status::Ok();
    char id[64];
    std::snprintf(
        id, sizeof id, "coordinator:%d:%08x", static_cast<int>(getpid()),
        static_cast<unsigned>(SplitMix64(static_cast<uint64_t>(t0_.time_since_epoch().count()))));
    auto edge = CoordinatorEdge::Create(opt_.dds, id);
    if (!edge.ok()) return edge.status();
    edge_ = std::move(edge).value();
    edge_->set_checkpoint_every(opt_.checkpoint_every_s);

    if (opt_.local_workers > 0) {
      auto bin = FindWorkerBinary();
      if (!bin.ok()) return bin.status();
      // The children obey this coordinator's participant alone, and say so.
      std::vector<std::string> args = {"--slots",
                                       "1",
                                       "--service",
                                       opt_.service,
                                       "--domain",
                                       std::to_string(opt_.dds.domain),
                                       "--quiet",
                                       "--coordinator",
                                       id,
                                       "--coordinator-guid",
                                       edge_->participant_guid()};
      std::map<std::string, std::string> env;
      if (!opt_.worker_dds_config.empty()) env["CYCLONEDDS_URI"] = opt_.worker_dds_config;
      env["DPW_HEARTBEAT"] = "";  // the heartbeat is this process's, not its children's
      env["DPW_SECURITY"] = "";   // the children's bundle is the one given here, if any
      if (!opt_.worker_security.empty())
        args.insert(args.end(), {"--security", opt_.worker_security});
      Status st = local_.Start(opt_.local_workers, *bin, args, env);
      if (!st.ok()) return st;
      spdlog::info("started {} local worker(s) ({})", opt_.local_workers, *bin);
    } else {
      spdlog::info("waiting for workers in partition {} (domain {})", opt_.dds.partition,
                   opt_.dds.domain);
    }
    return Status::Ok();
  }

  StatusOr<SweepOutcome> Go(const std::atomic<bool>& stop, const SweepExpansion* given) {
    if (Status loaded = given ? LoadFromExpansion(*given) : LoadFromStore(); !loaded.ok())
      return loaded;
    SweepOutcome out;
    out.total = scheduler_.counts().total();
    if (scheduler_.finished() && !recording()) return Finish(out, t0_, false);
    if (Status st = Start(); !st.ok()) return st;
    {
      const SchedulerCounts c = scheduler_.counts();
      spdlog::info("sweep {}: assigning {} job(s) ({} of {} done, {} failed)", sweep_, c.pending,
                   c.done, c.total(), c.failed);
    }

    auto last_tick = Clock::now();
    Heartbeat heartbeat(opt_.heartbeat);
    bool heartbeat_warned = false;
    while ((!scheduler_.finished() || recording()) && !stop.load()) {
      if (Status hb = heartbeat.Beat(); !hb.ok() && !heartbeat_warned) {
        spdlog::warn("{}", hb.message());
        heartbeat_warned = true;
      }
      if (Status st = Turn(&last_tick); !st.ok()) return st;
    }
    if (stop.load()) {
      if (Status s = Drain(); !s.ok()) return s;
    }
    return Finish(out, t0_, stop.load());
  }

 private:
  // Gives the scheduler the sweep's members, each computed from `given` (a member the
  // spec lacks is rebuilt from its row), and records the first jobs of a sweep recorded
  // while it runs.
  Status LoadFromExpansion(const SweepExpansion& given) {
    expansion_ = &given;
    index_.emplace(given);
    uint64_t members = 0;
    Status visited = store_.VisitSweepJobStates(sweep_, [&](const StoredJob& j) -> Status {
      ++members;
      const auto i = index_->Find(j.id);
      const bool open = j.state != JobState::kDone && j.state != JobState::kFailed;
      if (!i && open) {  // added by a later spec whose text was not stored (a crash)
        auto job = RebuildFromStore(j.id);
        if (!job.ok()) return job.status();
        loaded_[j.id] = std::move(job).value();
      }
      scheduler_.AddJob(j.id,
                        i      ? given.CellJob(*i / given.seeds()).episodes
                        : open ? loaded_.at(j.id).episodes
                               : 1,
                        PhaseOf(j.state), j.attempts, j.failures, j.resume_at, j.resume_digest);
      return Status::Ok();
    });
    if (!visited.ok()) return visited;
    // A sweep recorded while it runs holds a prefix of its jobs in id order (RecordSome).
    record_next_ = opt_.record_jobs && members < given.size() ? members : given.size();
    if (recording()) {
      // Said only when it takes more than the first batch.
      record_told_ = given.size() - record_next_ > kFirstRecordBatch;
      if (record_told_)
        spdlog::info("sweep {}: recording {} job(s) while it runs", sweep_,
                     given.size() - record_next_);
      if (Status st = RecordSome(kFirstRecordBatch, kRecordBusyS); !st.ok()) return st;
    }
    return Status::Ok();
  }

  // Gives the scheduler the sweep's members as stored, keeping the jobs still to run.
  Status LoadFromStore() {
    auto jobs = store_.LoadSweepJobs(sweep_, FindTask);
    if (!jobs.ok()) return jobs.status();
    for (auto& j : *jobs) {
      scheduler_.AddJob(j.id, j.job.episodes, PhaseOf(j.state), j.attempts, j.failures, j.resume_at,
                        j.resume_digest);
      if (j.state != JobState::kDone && j.state != JobState::kFailed)
        loaded_[j.id] = std::move(j.job);
    }
    return Status::Ok();
  }

  // One turn of the event loop: waits for the edge's events and applies them, ticks
  // every 250 ms (`last_tick`), records jobs, assigns, flushes and updates the progress.
  Status Turn(Clock::time_point* last_tick) {
    EdgeEvents ev;
    // While jobs are still to be recorded and no worker is there to serve, recording is
    // all there is to do: the wait is only a poll.
    const bool only_recording = recording() && scheduler_.live_slots() == 0;
    Status st = edge_->Wait(only_recording ? 0.0 : 0.05, &ev);
    if (!st.ok()) return st;
    const double now = Now();
    st = Apply(ev, now);
    if (!st.ok()) return st;
    if (Clock::now() - *last_tick > std::chrono::milliseconds(250)) {
      *last_tick = Clock::now();
      if (Status s = Tick(now); !s.ok()) return s;
    }
    // Recording keeps kRecordAhead jobs ready in short batches, also goes on when no
    // result came for a whole wait, and in long batches while no worker serves: a long
    // batch on every turn would hold back the workers' next assignments.
    if (recording() && (only_recording || scheduler_.counts().pending < kRecordAhead ||
                        (ev.chunks.empty() && ev.ends.empty()))) {
      if (Status s = RecordSome(record_batch_, only_recording ? kRecordIdleS : kRecordBusyS);
          !s.ok())
        return s;
    }
    // A coordinator that resumes after a crash may reuse attempt numbers it never
    // committed; results carry the assigning coordinator's id, so they cannot mix.
    for (const auto& a : scheduler_.Assign(now)) {
      if (Status s = store_.JobAssigned(a.job_id, a.attempt, a.worker_id, a.first_episode); !s.ok())
        return s;
      if (a.first_episode > 0)
        spdlog::info("job {} attempt {} starts at episode {} (checkpoint)", a.job_id, a.attempt,
                     a.first_episode);
      if (Status s = Send(a); !s.ok()) return s;
    }
    edge_->FlushAssignments();
    if (Status s = store_.MaybeFlush(); !s.ok()) return s;
    progress_.Update(Snapshot());
    return Status::Ok();
  }

  // The periodic work at `now`: timeouts (cancelled on their workers), resends and the
  // attempts given up, workers set aside, and the check that local workers still live.
  Status Tick(double now) {
    for (const auto& e : scheduler_.CheckTimeouts(now)) {
      if (Status s = Record(e); !s.ok()) return s;
      // Best effort: a worker that cannot be told keeps a stale attempt, whose
      // results are ignored.
      if (Status s = edge_->Cancel(e.worker_id, e.job_id); !s.ok())
        spdlog::debug("cancelling job {} on {}: {}", e.job_id, e.worker_id, s.message());
    }
    std::vector<SchedulerEvent> given_up;
    for (const auto& a : scheduler_.DueResends(now, &given_up))
      if (Status s = Send(a); !s.ok()) return s;
    for (const auto& e : given_up) {
      spdlog::warn("job {}: {}; reassigning", e.job_id, e.error);
      if (Status s = Record(e); !s.ok()) return s;
    }
    for (const auto& [worker, why] : scheduler_.TakeSetAside()) {
      spdlog::warn("worker {} set aside: {}; it gets no more jobs from this coordinator", worker,
                   why);
      if (Status s = store_.WorkerSetAside(worker, why); !s.ok()) return s;
    }
    if (opt_.local_workers > 0 && local_.Reap() == 0 &&
        scheduler_.live_workers() == scheduler_.set_aside_workers())
      return Status::Internal("every local worker exited; see their errors above");
    return Status::Ok();
  }

  // Jobs recorded before the first assignment; the recorded jobs kept pending ahead of
  // the assignments; the time a batch aims at while results come, and while none do.
  static constexpr uint64_t kFirstRecordBatch = 2000;
  static constexpr int64_t kRecordAhead = 2000;
  static constexpr double kRecordBusyS = 0.01;
  static constexpr double kRecordIdleS = 0.1;

  // True while jobs of the expansion are still to be recorded.
  bool recording() const { return expansion_ && record_next_ < expansion_->size(); }

  // Records the next `n` jobs in id order (one transaction), each slice in expansion
  // order, and gives the scheduler those that became members; sizes the next batch to
  // take about `seconds`. (In id order the three id-keyed indexes are written nearly in
  // order: a slice dirties a few of their pages, not one page per job.)
  Status RecordSome(uint64_t n, double seconds) {
    const auto t = Clock::now();
    const uint64_t end = std::min<uint64_t>(expansion_->size(), record_next_ + n);
    std::vector<uint64_t> slice;
    slice.reserve(end - record_next_);
    for (uint64_t r = record_next_; r < end; ++r) slice.push_back(index_->IndexAt(r));
    std::sort(slice.begin(), slice.end());
    std::vector<NewMember> added;
    if (Status s = store_.AddSweepJobsAt(sweep_, *expansion_, slice, &added); !s.ok()) return s;
    for (const NewMember& m : added) {
      const StoredJob& j = m.stored;
      scheduler_.AddJob(j.id, expansion_->CellJob(m.index / expansion_->seeds()).episodes,
                        PhaseOf(j.state), j.attempts, j.failures, j.resume_at, j.resume_digest);
    }
    record_next_ = end;
    const double took = std::chrono::duration<double>(Clock::now() - t).count();
    const double rate = static_cast<double>(slice.size()) / std::max(took, 1e-4);
    record_batch_ = std::clamp<uint64_t>(static_cast<uint64_t>(rate * seconds), 100, 50000);
    if (!recording() && record_told_) spdlog::info("sweep {}: every job recorded", sweep_);
    return Status::Ok();
  }

  // Sends assignment `a`, with the job's stored checkpoint when it starts from one (read
  // from the store only then: records are not held in memory).
  Status Send(const Assignment& a) {
    auto found = JobFor(a.job_id);
    if (!found.ok()) return found.status();
    const Job& job = *found;
    if (a.first_episode <= 0) return edge_->Assign(a.job_id, a.attempt, a.worker_id, job);
    auto c = store_.LoadCheckpoint(a.job_id);
    if (!c.ok()) return c.status();
    if (!*c || (*c)->next_episode != a.first_episode)
      return Status::Internal("job " + a.job_id + ": the checkpoint at episode " +
                              std::to_string(a.first_episode) + " is not in the store");
    return edge_->Assign(a.job_id, a.attempt, a.worker_id, job, &(*c)->record);
  }

  // Returns the job `id`: from the expansion, else as rebuilt from the store.
  StatusOr<Job> JobFor(const std::string& id) const {
    if (auto it = loaded_.find(id); it != loaded_.end()) return it->second;
    if (index_) {
      if (const auto i = index_->Find(id)) return expansion_->JobAt(*i);
    }
    return Status::Internal("job " + id + " of sweep " + sweep_ + " is not known");
  }

  // Returns job `id` as the store holds it, checked against its id.
  StatusOr<Job> RebuildFromStore(const std::string& id) {
    auto d = store_.GetJob(id);
    if (!d.ok()) return d.status();
    if (!*d) return Status::NotFound("job " + id + ": not stored");
    const TaskSchema* schema = FindTask((*d)->task);
    if (!schema)
      return Status::InvalidArgument("job " + id + ": unknown task '" + (*d)->task + "'");
    auto job =
        MakeJob(*schema, (*d)->params, static_cast<int64_t>((*d)->summary.seed), (*d)->episodes);
    if (!job.ok())
      return Status::Corruption("job " + id + ": stored job: " + job.status().message());
    if (JobId(*job) != id)
      return Status::Corruption("job " + id + ": its stored parameters give another id (" +
                                JobId(*job) + "); did task '" + (*d)->task + "' change?");
    return job;
  }

  // Interrupted: asks every outstanding attempt to stop and takes events for up to
  // kDrainS, until each has reported its end, so that running jobs' final checkpoints
  // (and the rows before them) are stored.
  Status Drain() {
    constexpr double kDrainS = 3.0;
    const auto outstanding = scheduler_.Outstanding();
    if (outstanding.empty() || !edge_) return Status::Ok();
    std::map<std::string, std::string> where;  // job → worker
    for (const auto& w : seen_)
      for (const auto& id : scheduler_.JobsOn(w.first)) where[id] = w.first;
    for (const auto& [id, worker] : where)
      if (Status s = edge_->Cancel(worker, id); !s.ok())
        spdlog::debug("cancelling job {} on {}: {}", id, worker, s.message());
    spdlog::info(
        "interrupted: waiting up to {:g} s for {} running job(s) to stop with a "
        "checkpoint",
        kDrainS, where.size());
    const auto until = Clock::now() + std::chrono::duration<double>(kDrainS);
    while (!scheduler_.Outstanding().empty() && Clock::now() < until) {
      EdgeEvents ev;
      if (Status st = edge_->Wait(0.05, &ev); !st.ok()) return st;
      if (Status st = Apply(ev, Now()); !st.ok()) return st;
    }
    return Status::Ok();
  }

  double Now() const { return std::chrono::duration<double>(Clock::now() - epoch_).count(); }

  ProgressSnapshot Snapshot() const {
    const SchedulerCounts c = scheduler_.counts();
    ProgressSnapshot s;
    s.total = c.total() + (recording() ? expansion_->size() - record_next_ : 0);
    s.done = c.done;
    s.running = c.running;
    s.queued = c.queued;
    s.failed = c.failed;
    s.workers = scheduler_.live_workers();
    s.slots = scheduler_.live_slots();
    s.episodes = episodes_;
    return s;
  }

  Status Record(const SchedulerEvent& e) {
    switch (e.kind) {
      case SchedulerEvent::Kind::kDone:
        ++done_this_run_;
        ++unrecorded_done_[e.worker_id];
        job_cpu_seconds_ += e.cpu_seconds;
        loaded_.erase(e.job_id);
        spdlog::debug("job {} done by {}; jobs done: {}", e.job_id, e.worker_id,
                      scheduler_.counts().done);
        return store_.JobDone(e.job_id, e.digest, e.cpu_seconds);
      case SchedulerEvent::Kind::kRetry:
        spdlog::warn("job {} attempt {} failed ({} of {}): {}", e.job_id, e.attempt, e.failures,
                     opt_.scheduler.max_attempts, e.error);
        return store_.JobRetry(e.job_id, e.failures, e.error, e.keep_below);
      case SchedulerEvent::Kind::kFailed:
        spdlog::error("job {} failed for good after {} attempts: {}", e.job_id, e.failures,
                      e.error);
        loaded_.erase(e.job_id);
        return store_.JobFailed(e.job_id, e.failures, e.error, e.keep_below);
      case SchedulerEvent::Kind::kRequeued:
        spdlog::debug("job {} attempt {} requeued: {}", e.job_id, e.attempt, e.error);
        return store_.JobRetry(e.job_id, e.failures, e.error, e.keep_below);
    }
    return Status::Ok();
  }

  // Logs a report the scheduler did not take (stale ones are normal: not logged).
  void Ignored(ReportVerdict v, const char* what, const std::string& job_id, int64_t attempt,
               const std::string& worker) {
    switch (v) {
      case ReportVerdict::kUnknownJob:
        spdlog::warn("ignored a {} from {} for job {}, which is not in sweep {}", what, worker,
                     job_id, sweep_);
        break;
      case ReportVerdict::kNotAssignee:
        // 1, 2, 4, 8, …: visible in the log without flooding it.
        ++not_assignee_;
        if ((not_assignee_ & (not_assignee_ - 1)) == 0)
          spdlog::warn(
              "ignored {} report(s) in all from workers not given the attempt; the "
              "latest, a {} of job {} attempt {}, came from {}",
              not_assignee_, what, job_id, attempt, worker);
        break;
      default:
        break;
    }
  }

  Status Apply(const EdgeEvents& ev, double now) {
    for (const auto& w : ev.workers_up) {
      const bool known = seen_.count(w.worker_id) > 0;
      scheduler_.WorkerUp(w.worker_id, w.slots);
      auto& last = seen_[w.worker_id];
      if (!known || now - last > 5.0) {
        last = now;
        if (!known) spdlog::debug("worker {} joined with {} slot(s)", w.worker_id, w.slots);
        WorkerRecord r{w.worker_id, w.host, w.pid, w.slots, w.version, 0, sweep_};
        if (Status s = store_.WorkerSeen(r); !s.ok()) return s;
        if (Status s = RecordJobsDone(w.worker_id); !s.ok()) return s;
      }
    }
    for (const auto& c : ev.chunks) {
      // A job's first chunk that does not end it: the worker has started it (a job that
      // ends in its first chunk goes from queued to done).
      const bool starts = !c.last && scheduler_.phase(c.job_id) == JobPhase::kQueued;
      const ReportVerdict v = scheduler_.OnChunk(c.job_id, c.attempt, c.worker_id, c.first,
                                                 c.rows.data(), c.rows.size(), now);
      if (v == ReportVerdict::kAccepted) {
        if (Status s = store_.AppendCurve(c.job_id, c.rows.data(), c.rows.size()); !s.ok())
          return s;
        if (starts) {
          if (Status s = store_.JobStarted(c.job_id); !s.ok()) return s;
        }
        episodes_ += static_cast<int64_t>(c.rows.size());
        if (Status s = TakeCheckpoint(c); !s.ok()) return s;
        if (c.last) {
          AttemptReport done;
          done.job_id = c.job_id;
          done.attempt = c.attempt;
          done.kind = AttemptKind::kDone;
          done.episodes = c.first + static_cast<int64_t>(c.rows.size());
          done.digest = c.digest;
          done.cpu_seconds = c.cpu_seconds;
          SchedulerEvent out;
          if (scheduler_.OnFinished(done, c.worker_id, now, &out) == ReportVerdict::kAccepted) {
            if (Status s = Record(out); !s.ok()) return s;
          }
        }
      } else if (v == ReportVerdict::kRejected) {
        spdlog::warn(
            "rejected a curve chunk of job {} attempt {} from {}: episodes {}..{} do not "
            "continue the curve or exceed the job's episodes",
            c.job_id, c.attempt, c.worker_id, c.first,
            static_cast<int64_t>(static_cast<uint64_t>(c.first) + c.rows.size() - 1));
      } else {
        Ignored(v, "curve chunk", c.job_id, c.attempt, c.worker_id);
      }
    }
    for (const auto& e : ev.ends) {
      SchedulerEvent out;
      const ReportVerdict v = scheduler_.OnFinished(e.report, e.worker_id, now, &out);
      if (v != ReportVerdict::kAccepted) {
        Ignored(v, "job status", e.report.job_id, e.report.attempt, e.worker_id);
      } else if (e.report.kind != AttemptKind::kAccepted) {  // the attempt ended
        if (Status s = Record(out); !s.ok()) return s;
      }
    }
    for (const auto& w : ev.workers_lost) {
      const auto events = scheduler_.WorkerLost(w, now);
      if (seen_.erase(w)) spdlog::info("worker {} left ({} job(s) to reassign)", w, events.size());
      for (const auto& e : events)
        if (Status s = Record(e); !s.ok()) return s;
      if (Status s = RecordJobsDone(w); !s.ok()) return s;
      if (Status s = store_.WorkerLeft(w); !s.ok()) return s;
    }
    return Status::Ok();
  }

  // Adds the jobs `worker` did since the last call to its record.
  Status RecordJobsDone(const std::string& worker) {
    auto it = unrecorded_done_.find(worker);
    if (it == unrecorded_done_.end()) return Status::Ok();
    const int64_t n = it->second;
    unrecorded_done_.erase(it);
    return store_.WorkerJobsDone(worker, n);
  }

  // Stores the checkpoint chunk `c` (just accepted) carries, if the scheduler takes it:
  // in the open transaction with the chunk's rows.
  Status TakeCheckpoint(const ChunkIn& c) {
    if (c.refused_checkpoint_bytes > 0) {
      spdlog::warn(
          "job {} attempt {}: ignored a checkpoint of {} bytes from {} (over the {} MiB "
          "limit)",
          c.job_id, c.attempt, c.refused_checkpoint_bytes, c.worker_id, kMaxCheckpointBytes >> 20);
      return Status::Ok();
    }
    if (c.checkpoint.empty()) return Status::Ok();
    const int64_t next = c.first + static_cast<int64_t>(c.rows.size());
    const ReportVerdict v = scheduler_.OnCheckpoint(c.job_id, c.attempt, c.worker_id, next);
    if (v != ReportVerdict::kAccepted) {
      spdlog::debug("job {} attempt {}: checkpoint at episode {} not taken", c.job_id, c.attempt,
                    next);
      return Status::Ok();
    }
    spdlog::debug("job {} attempt {}: checkpoint at episode {} stored ({} bytes)", c.job_id,
                  c.attempt, next, c.checkpoint.size());
    return store_.SaveCheckpoint(c.job_id, next, scheduler_.resume_digest(c.job_id), c.checkpoint);
  }

  StatusOr<SweepOutcome> Finish(SweepOutcome out, Clock::time_point t0, bool interrupted) {
    progress_.Finish();
    // Jobs still out were not finished by this run: the store must not call them running.
    for (const auto& id : scheduler_.Outstanding())
      if (Status s = store_.JobRetry(id, scheduler_.failures(id), "coordinator stopped",
                                     scheduler_.resume_at(id));
          !s.ok())
        return s;
    while (!unrecorded_done_.empty()) {
      const std::string worker = unrecorded_done_.begin()->first;  // erased by the call
      if (Status s = RecordJobsDone(worker); !s.ok()) return s;
    }
    if (Status s = store_.Flush(); !s.ok()) return s;
    // The store is final: results that arrive while the workers stop are not needed. The
    // workers exit on the shutdown message (SIGTERM after a grace period) while the
    // sweep's state is written.
    const bool told = edge_ && opt_.local_workers > 0;
    if (told) {
      // Workers that miss it are stopped by SIGTERM after the grace period (Close).
      if (Status s = edge_->Shutdown(""); !s.ok())
        spdlog::warn("telling the local workers to shut down: {}", s.message());
    }
    const SchedulerCounts c = scheduler_.counts();
    out.done = c.done;
    out.failed = c.failed;
    out.total = c.total() + (recording() ? expansion_->size() - record_next_ : 0);
    out.done_this_run = done_this_run_;
    out.job_cpu_seconds = job_cpu_seconds_;
    out.interrupted = interrupted;
    const std::string state = interrupted ? "interrupted" : c.failed > 0 ? "failed" : "done";
    const Status set = store_.SetSweepState(sweep_, state);
    told_ = told;
    out.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!set.ok()) return set;
    return out;
  }

 public:
  void Close() {
    // The domain is left (Cyclone delivers what is written first) while the workers exit.
    std::thread leave([this] { edge_.reset(); });
    local_.Stop(std::chrono::seconds(10),
                told_ ? std::chrono::milliseconds(500) : std::chrono::milliseconds(0));
    leave.join();
  }

 private:
  ResultsWriter& store_;
  std::string sweep_;
  SweepRunOptions opt_;
  Scheduler scheduler_;
  ProgressReporter progress_;
  std::unique_ptr<CoordinatorEdge> edge_;
  LocalWorkers local_;
  const SweepExpansion* expansion_ = nullptr;     // the spec's jobs, computed when sent
  std::optional<SweepJobIndex> index_;            // … found by id
  std::unordered_map<std::string, Job> loaded_;   // unfinished jobs rebuilt from the store
  std::unordered_map<std::string, double> seen_;  // live workers → last recorded
  std::unordered_map<std::string, int64_t> unrecorded_done_;  // worker → jobs done, not yet stored
  uint64_t record_next_ = 0;      // the next job of the expansion to record (recording())
  uint64_t record_batch_ = 2000;  // … how many at a time
  bool record_told_ = false;      // the log said that the run records jobs
  int64_t episodes_ = 0;
  int64_t not_assignee_ = 0;  // reports ignored because their worker was not the assignee
  int64_t done_this_run_ = 0;
  double job_cpu_seconds_ = 0;
  bool told_ = false;  // the local workers were sent the shutdown message
  Clock::time_point epoch_ = Clock::now();
  Clock::time_point t0_ = Clock::now();
};

SweepRunner::SweepRunner(ResultsWriter& store, const std::string& sweep,
                         const SweepRunOptions& options)
    : loop_(std::make_unique<Loop>(store, sweep, options)) {}

SweepRunner::~SweepRunner() { Close(); }

void SweepRunner::Close() { loop_->Close(); }

Status SweepRunner::Start() { return loop_->Start(); }

StatusOr<SweepOutcome> SweepRunner::Run(const std::atomic<bool>& stop, const SweepExpansion* jobs) {
  return loop_->Go(stop, jobs);
}

}  // namespace dpw
