// The scheduler: which job runs where, attempts, failures, timeouts. Pure: no DDS, no
// SQLite, no clock (times are passed in, in seconds). The coordinator's DDS side feeds it
// events and carries out what it returns.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/attempt_report.h"
#include "common/curve.h"
#include "idl/timings.h"

namespace dpw {

// Tunables. Value type.
struct SchedulerOptions {
  int64_t max_attempts = 3;      // failures after which a job is failed for good
  double job_timeout_s = 60.0;   // a started job silent this long is a failure
  int64_t queue_per_slot = 1;    // credits beyond busy slots, per slot (prefetch)
  int64_t refill_batch = 1;      // a worker with jobs queued is refilled only once this
                                 // many credits are free (several assignments per packet)
  double ack_timeout_s = protocol::kResendAfterS;  // resend an unacknowledged assignment
  int64_t max_sends = protocol::kMaxSends;  // … this many sends, then give it to another worker
  int64_t strikes_to_set_aside = protocol::kStrikesToSetAside;  // a worker this many times
                                 // in a row silent (timed out, never acknowledged) or with a
                                 // wrong curve gets no more work
};

// Where a job stands in the scheduler.
enum class JobPhase { kPending, kQueued, kRunning, kDone, kFailed };

// A job to send: `job_id` as attempt `attempt` to `worker_id`.
struct Assignment {
  std::string job_id;
  std::string worker_id;
  int64_t attempt = 0;
  int64_t first_episode = 0;  // > 0: the attempt continues from the job's checkpoint there
};

// Something the driver must record (and, for kRetry/kFailed of a live worker's job,
// possibly cancel on that worker). Value type.
struct SchedulerEvent {
  enum class Kind {
    kDone,      // every episode stored and the digest matched
    kRetry,     // a failed attempt; the job is pending again (failures counted)
    kFailed,    // failed max_attempts times; final
    kRequeued,  // pending again without a failure (interrupted, or queued on a lost worker)
  };
  Kind kind;
  std::string job_id;
  std::string worker_id;  // the worker of the attempt that ended
  int64_t attempt = 0;
  int64_t failures = 0;
  std::string error;      // why (kRetry, kFailed, kRequeued)
  uint64_t digest = 0;    // kDone
  double cpu_seconds = 0; // kDone
  int64_t keep_below = 0;  // kRetry, kFailed, kRequeued: the store keeps the rows (and the
                           // checkpoint) of episodes < keep_below; 0: deletes them all
};

// How a report was taken.
enum class ReportVerdict {
  kAccepted,    // applied
  kStale,       // for an attempt that is not the current one: ignored
  kUnknownJob,  // no such job: ignored
  kRejected,    // malformed for the current attempt (out of order, too many episodes)
  kNotAssignee, // from a worker the current attempt was not given to: ignored
};

// Counts by phase. Value type.
struct SchedulerCounts {
  int64_t pending = 0, queued = 0, running = 0, done = 0, failed = 0;
  int64_t total() const { return pending + queued + running + done + failed; }
};

// Assigns pending jobs to free credits of live workers (slots × (1 + queue_per_slot)
// outstanding jobs each), numbers attempts, verifies results and retries failures. A
// report counts only from the worker the attempt was given to. A job is not given again
// to a worker it failed or timed out on while another worker could take it, and a worker
// that is silent or wrong strikes_to_set_aside times in a row is set aside. Not thread-safe.
class Scheduler {
 public:
  // Creates an empty scheduler.
  explicit Scheduler(const SchedulerOptions& options);

  // Registers job `id` with `episodes` episodes. `done`/`failed` jobs are final; anything
  // else starts pending. `attempts` and `failures` continue from the store; a
  // `resume_at` > 0 (with the digest state of the rows before it) is the job's resume
  // point: a stored checkpoint, its rows before it stored.
  void AddJob(const std::string& id, int64_t episodes, JobPhase phase, int64_t attempts,
              int64_t failures, int64_t resume_at = 0, uint64_t resume_digest = 0);

  // A worker is alive with `slots` slots (first announcement or an update). Being alive is
  // not progress: it extends no job's deadline.
  void WorkerUp(const std::string& worker, int64_t slots);
  // A worker is gone. Its started jobs are failures (kRetry/kFailed); its queued jobs go
  // back to pending (kRequeued). Returns the events.
  std::vector<SchedulerEvent> WorkerLost(const std::string& worker, double now);

  // Returns new assignments filling the free credits of live workers that are not set
  // aside, pending jobs in their order (retries first) except that a job skips the workers
  // it failed on while another live worker could take it; a worker that still has jobs
  // queued is filled only once refill_batch of its credits are free. Each assignment
  // increments the job's attempt.
  std::vector<Assignment> Assign(double now);

  // `worker` acknowledged attempt `attempt` of job `id` (it holds it, queued or running).
  ReportVerdict OnAccepted(const std::string& id, int64_t attempt, const std::string& worker,
                           double now);
  // Returns the assignments to send again: queued, not acknowledged, last sent more than
  // ack_timeout_s ago. An assignment sent max_sends times without an acknowledgement goes
  // back to pending instead (kRequeued in `events`).
  std::vector<Assignment> DueResends(double now, std::vector<SchedulerEvent>* events);
  // Episodes [first, first + n) of attempt `attempt` of job `id` arrived from `worker`;
  // they must follow the ones already accepted. Folds them into the job's digest.
  ReportVerdict OnChunk(const std::string& id, int64_t attempt, const std::string& worker,
                        int64_t first, const EpisodeStats* rows, size_t n, double now);
  // The chunk of attempt `attempt` of job `id` from `worker` that was just accepted carried
  // a checkpoint at `next_episode`. Taken (kAccepted) only for the current attempt, from
  // its worker, with next_episode == the episodes received so far (0 < it < episodes):
  // the job's resume point becomes (next_episode, the digest of the rows received), the
  // point later attempts start at. kRejected when the episode does not fit.
  ReportVerdict OnCheckpoint(const std::string& id, int64_t attempt, const std::string& worker,
                             int64_t next_episode);
  // Returns job `id`'s resume point: the first episode a new attempt runs (0: none), and
  // the digest state of the rows before it.
  int64_t resume_at(const std::string& id) const;
  uint64_t resume_digest(const std::string& id) const;

  // `worker` reported the end of an attempt: kDone with every episode received and a
  // matching digest → kDone; kDone otherwise or kFailed → a failure; kInterrupted →
  // kRequeued; kAccepted is OnAccepted. `event` receives what happened when the verdict
  // is kAccepted and the attempt ended.
  ReportVerdict OnFinished(const AttemptReport& report, const std::string& worker, double now,
                           SchedulerEvent* event);

  // Returns failures for started jobs silent past the timeout, and for acknowledged
  // queued jobs whose worker has shown no progress past it (each a strike on the worker),
  // and requeues (kRequeued) the unstarted jobs of workers set aside.
  std::vector<SchedulerEvent> CheckTimeouts(double now);

  // Returns the counts.
  SchedulerCounts counts() const { return counts_; }
  // Returns true iff no job is pending, queued or running.
  bool finished() const { return counts_.pending + counts_.queued + counts_.running == 0; }
  // Returns the phase of job `id` (kPending when unknown).
  JobPhase phase(const std::string& id) const;
  // Returns the current attempt of job `id` (0 when never assigned or unknown).
  int64_t attempt(const std::string& id) const;
  // Returns the failures of job `id` so far (0 when unknown).
  int64_t failures(const std::string& id) const;
  // Returns every queued or running job.
  std::vector<std::string> Outstanding() const;
  // Returns the number of live workers (set aside or not) and the slots of those in use.
  int64_t live_workers() const { return static_cast<int64_t>(workers_.size()); }
  int64_t live_slots() const;
  // Returns the number of live workers set aside.
  int64_t set_aside_workers() const;
  // Returns true iff `worker` is live and set aside.
  bool set_aside(const std::string& worker) const;
  // Returns the workers set aside since the last call, with why, and forgets them.
  std::vector<std::pair<std::string, std::string>> TakeSetAside();
  // Returns the jobs outstanding on `worker` (queued or running).
  std::vector<std::string> JobsOn(const std::string& worker) const;

 private:
  struct JobEntry {
    int64_t episodes = 0;
    JobPhase phase = JobPhase::kPending;
    int64_t attempt = 0;
    int64_t failures = 0;
    std::string worker;
    int64_t received = 0;  // episodes accepted for the current attempt
    CurveDigest digest;
    double deadline = 0;   // timeout of an acknowledged attempt
    bool acked = false;    // the worker acknowledged the current attempt
    int64_t sends = 0;     // times the current attempt was sent
    double sent_at = 0;    // last send
    std::vector<std::string> avoid;  // workers it failed, timed out or went unheard on
    int64_t resume_at = 0;           // the resume point: attempts start here (0: none)
    uint64_t resume_digest = 0;      // the digest state of the rows [0, resume_at)
  };
  struct WorkerEntry {
    int64_t slots = 0;
    std::set<std::string> jobs;  // queued or running here
    int64_t strikes = 0;         // silent or wrong attempts in a row
    bool set_aside = false;
  };

  void SetPhase(JobEntry* job, JobPhase phase);
  // Returns job `id` if `attempt` is its current, unfinished attempt; else nullptr with
  // the verdict (kUnknownJob or kStale) in `*verdict`.
  JobEntry* Current(const std::string& id, int64_t attempt, ReportVerdict* verdict);
  // Ends the current attempt of `id` as a failure; returns kRetry or kFailed. With
  // `drop_resume` (a reported failure, a wrong curve) the resume point goes back to 0, so
  // that a bad checkpoint cannot fail every attempt; else it is kept.
  SchedulerEvent Fail(const std::string& id, JobEntry* job, const std::string& error,
                      bool drop_resume = false);
  // Ends the current attempt of `id` without a failure; returns kRequeued.
  SchedulerEvent Requeue(const std::string& id, JobEntry* job, const std::string& why);
  // The current attempt of `job` went wrong on its worker: the job avoids that worker
  // from now on and, when `strike`, the worker gets a strike (set aside at the limit;
  // CheckTimeouts then requeues what it holds but has not started).
  void Blame(JobEntry* job, bool strike);
  // Returns true iff `job` may go to `worker`: not one it avoids, unless every live
  // worker in use is one it avoids.
  bool MayRun(const JobEntry& job, const std::string& worker) const;
  void Detach(const std::string& id, JobEntry* job);
  void Progress(const std::string& worker, double now);

  SchedulerOptions opt_;
  std::unordered_map<std::string, JobEntry> jobs_;
  std::deque<std::string> pending_;
  std::map<std::string, WorkerEntry> workers_;
  SchedulerCounts counts_;
  std::vector<std::pair<std::string, std::string>> set_aside_news_;
};

}  // namespace dpw
