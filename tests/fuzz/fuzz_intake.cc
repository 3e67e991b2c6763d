// Fuzz target: the coordinator's intake of samples (coordinator/dds_intake) and the pure
// scheduler driven by a fuzzed sequence of worker announcements and losses, assignment
// rounds, acknowledgements, chunks, ends, timeouts and resends. Invariants are checked
// after every call: the phase counts sum to the jobs, a job is done only with all its
// episodes and the digest of exactly those, done and failed are final, attempts only grow,
// outstanding jobs sit on live workers within their credits.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "coordinator/service/dds_intake.h"
#include "coordinator/service/scheduler.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/fuzz_sample.h"

namespace {

using dpw::fuzz::Check;

// What the target knows of one job, beside the scheduler.
struct Shadow {
  int64_t episodes = 0;
  int64_t attempt = 0;                  // last seen current attempt
  std::vector<dpw::EpisodeStats> rows;  // accepted for that attempt
  std::string worker;                   // it was given to
  bool final = false;                   // done or failed seen
  dpw::JobPhase final_phase = dpw::JobPhase::kPending;
};

class Driver {
 public:
  explicit Driver(FuzzedDataProvider& p) : p_(p) {
    opt_.max_attempts = p.ConsumeIntegralInRange<int64_t>(1, 4);
    opt_.queue_per_slot = p.ConsumeIntegralInRange<int64_t>(0, 2);
    opt_.refill_batch = p.ConsumeIntegralInRange<int64_t>(1, 3);
    opt_.max_sends = p.ConsumeIntegralInRange<int64_t>(1, 4);
    opt_.job_timeout_s = 5;
    opt_.ack_timeout_s = 0.3;
    sched_ = std::make_unique<dpw::Scheduler>(opt_);
    const int jobs = p.ConsumeIntegralInRange(1, 8);
    for (int i = 0; i < jobs; ++i) {
      const std::string id = "j" + std::to_string(i);
      const int64_t episodes = p.ConsumeIntegralInRange<int64_t>(1, 6);
      sched_->AddJob(id, episodes, dpw::JobPhase::kPending, 0, 0);
      shadow_[id].episodes = episodes;
    }
  }

  void Run() {
    while (p_.remaining_bytes() > 0 && steps_++ < 400) {
      now_ += p_.ConsumeIntegralInRange(0, 3) * 0.25;
      switch (p_.ConsumeIntegralInRange(0, 7)) {
        case 0:
          WorkerUp();
          break;
        case 1:
          Lost();
          break;
        case 2:
          Assign();
          break;
        case 3:
          End(/*accepted_only=*/true);
          break;
        case 4:
          Chunk();
          break;
        case 5:
          End(false);
          break;
        case 6:
          Events(sched_->CheckTimeouts(now_));
          break;
        default: {
          std::vector<dpw::SchedulerEvent> ev;
          const auto resend = sched_->DueResends(now_, &ev);
          for (const auto& a : resend) CheckAssignment(a, /*fresh=*/false);
          Events(ev);
        }
      }
      CheckInvariants();
    }
  }

 private:
  std::string JobId() {
    if (p_.ConsumeIntegralInRange(0, 9) == 0) return p_.ConsumeRandomLengthString(32);
    return "j" + std::to_string(p_.ConsumeIntegralInRange(0, 8));
  }
  std::string WorkerId() { return "w" + std::to_string(p_.ConsumeIntegralInRange(0, 3)); }
  int64_t Attempt(const std::string& id) {
    if (p_.ConsumeIntegralInRange(0, 4) == 0) return p_.ConsumeIntegral<uint32_t>();
    return sched_->attempt(id);
  }

  void WorkerUp() {
    dpw_idl_WorkerStatus s{};
    dpw::fuzz::FillString(p_, s.worker_id, WorkerId());
    dpw::fuzz::FillString(p_, s.host);
    dpw::fuzz::FillString(p_, s.version);
    s.pid = p_.ConsumeIntegral<int32_t>();
    s.slots =
        p_.ConsumeBool() ? p_.ConsumeIntegralInRange<int32_t>(1, 3) : p_.ConsumeIntegral<int32_t>();
    s.busy = p_.ConsumeIntegral<int32_t>();
    s.queued = p_.ConsumeIntegral<int32_t>();
    s.jobs_done = p_.ConsumeIntegral<uint64_t>();
    const dpw::WorkerInfo u = dpw::WorkerFromSample(s);
    Check(u.worker_id == s.worker_id && u.slots == s.slots && u.jobs_done == s.jobs_done,
          "worker update copies the sample");
    sched_->WorkerUp(u.worker_id, u.slots);  // as the sweep runner does, whatever the value
    int64_t& most = slots_[u.worker_id];     // credits may shrink below what it holds
    most = std::max(most, u.slots);
  }

  void Lost() {
    const std::string w = WorkerId();
    slots_.erase(w);
    Events(sched_->WorkerLost(w, now_));
  }

  void Assign() {
    for (const auto& a : sched_->Assign(now_)) CheckAssignment(a, true);
  }

  void CheckAssignment(const dpw::Assignment& a, bool fresh) {
    Check(slots_.count(a.worker_id) > 0, "assigned to a live worker", a.worker_id);
    auto& sh = shadow_.at(a.job_id);
    Check(!sh.final, "a final job is not assigned", a.job_id);
    if (fresh) {
      Check(a.attempt > sh.attempt, "attempts grow", a.job_id);
    } else {
      Check(a.attempt == sh.attempt, "a resend is of the current attempt", a.job_id);
    }
    if (a.attempt != sh.attempt) sh.rows.clear();
    sh.attempt = a.attempt;
    sh.worker = a.worker_id;
  }

  void Chunk() {
    const std::string id = JobId();
    std::vector<dpw_idl_EpisodeRow> rows(p_.ConsumeIntegralInRange<size_t>(0, 7));
    for (auto& r : rows) {
      r.train_return = p_.ConsumeFloatingPoint<double>();
      r.test_return = p_.ConsumeFloatingPoint<double>();
      r.steps = p_.ConsumeIntegral<int64_t>();
      r.n_states = p_.ConsumeIntegral<int64_t>();
      r.n_actions = p_.ConsumeIntegral<int64_t>();
    }
    dpw_idl_CurveChunk c{};
    dpw::fuzz::FillString(p_, c.job_id, id);
    dpw::fuzz::FillString(p_, c.worker_id, WorkerId());
    dpw::fuzz::FillString(p_, c.coordinator_id);
    c.attempt = static_cast<uint32_t>(Attempt(c.job_id));
    auto it = shadow_.find(c.job_id);
    const int64_t next = it != shadow_.end() ? static_cast<int64_t>(it->second.rows.size()) : 0;
    c.first_episode = p_.ConsumeBool() ? next : p_.ConsumeIntegral<int64_t>();
    c.rows._length = c.rows._maximum = static_cast<uint32_t>(rows.size());
    c.rows._buffer = rows.data();
    c.last = p_.ConsumeBool();
    c.cpu_seconds = p_.ConsumeFloatingPoint<double>();
    const dpw::ChunkIn in = dpw::ChunkFromSample(c);
    Check(in.rows.size() == rows.size() && in.job_id == c.job_id && in.attempt == c.attempt,
          "chunk copies the sample");
    for (size_t i = 0; i < in.rows.size(); ++i)
      Check(in.rows[i].episode == static_cast<int64_t>(static_cast<uint64_t>(c.first_episode) + i),
            "episodes numbered from the first");
    // As the sweep runner does: the chunk, then for a last chunk the end of the attempt.
    const auto v =
        sched_->OnChunk(in.job_id, in.attempt, in.worker_id, in.first, in.rows.data(),
                        in.rows.size(), now_);
    if (v != dpw::ReportVerdict::kAccepted) return;
    auto& sh = shadow_.at(in.job_id);
    Check(in.attempt == sh.attempt && in.first == static_cast<int64_t>(sh.rows.size()),
          "accepted chunks continue the current attempt", in.job_id);
    Check(in.worker_id == sh.worker, "accepted chunks come from the assigned worker", in.job_id);
    sh.rows.insert(sh.rows.end(), in.rows.begin(), in.rows.end());
    Check(static_cast<int64_t>(sh.rows.size()) <= sh.episodes, "no more episodes than the job's");
    if (!in.last) return;
    const uint64_t digest =
        p_.ConsumeBool() ? dpw::DigestOf(sh.rows) : p_.ConsumeIntegral<uint64_t>();
    dpw::AttemptReport done;
    done.job_id = in.job_id;
    done.attempt = in.attempt;
    done.kind = dpw::AttemptKind::kDone;
    done.episodes = in.first + static_cast<int64_t>(in.rows.size());
    done.digest = digest;
    done.cpu_seconds = in.cpu_seconds;
    dpw::SchedulerEvent out;
    if (sched_->OnFinished(done, in.worker_id, now_, &out) == dpw::ReportVerdict::kAccepted)
      Events({out});
  }

  void End(bool accepted_only) {
    dpw_idl_JobStatus s{};
    dpw::fuzz::FillString(p_, s.job_id, JobId());
    dpw::fuzz::FillString(p_, s.worker_id, WorkerId());
    dpw::fuzz::FillString(p_, s.coordinator_id);
    dpw::fuzz::FillString(p_, s.error);
    s.attempt = static_cast<uint32_t>(Attempt(s.job_id));
    const uint32_t state = p_.ConsumeIntegralInRange<uint32_t>(0, 4);
    dpw::fuzz::SetRawEnum(&s.state, accepted_only ? uint32_t{dpw_idl_JOB_RUNNING}
                                    : state == 4  ? p_.ConsumeIntegral<uint32_t>()
                                                  : state);
    auto it = shadow_.find(s.job_id);
    s.episodes_done = p_.ConsumeBool() && it != shadow_.end()
                          ? static_cast<int64_t>(it->second.rows.size())
                          : p_.ConsumeIntegral<int64_t>();
    s.curve_digest = p_.ConsumeBool() && it != shadow_.end() ? dpw::DigestOf(it->second.rows)
                                                             : p_.ConsumeIntegral<uint64_t>();
    s.cpu_seconds = p_.ConsumeFloatingPoint<double>();
    const dpw::EndIn e = dpw::EndFromSample(s);
    const dpw::AttemptReport& r = e.report;
    Check(r.job_id == s.job_id && r.error == s.error && r.attempt == s.attempt &&
              e.worker_id == s.worker_id,
          "end copies the sample");
    dpw::SchedulerEvent out;
    const auto v = sched_->OnFinished(r, e.worker_id, now_, &out);
    if (v == dpw::ReportVerdict::kAccepted) {
      Check(e.worker_id == shadow_.at(r.job_id).worker, "reports count from the assigned worker",
            r.job_id);
      if (r.kind != dpw::AttemptKind::kAccepted) Events({out});
    }
  }

  void Events(const std::vector<dpw::SchedulerEvent>& events) {
    for (const auto& ev : events) {
      auto& sh = shadow_.at(ev.job_id);
      Check(!sh.final, "no event after a job is final", ev.job_id);
      if (ev.kind == dpw::SchedulerEvent::Kind::kDone) {
        Check(static_cast<int64_t>(sh.rows.size()) == sh.episodes, "done with every episode",
              ev.job_id);
        Check(ev.digest == dpw::DigestOf(sh.rows), "done with the digest of its rows", ev.job_id);
        sh.final = true;
        sh.final_phase = dpw::JobPhase::kDone;
      } else if (ev.kind == dpw::SchedulerEvent::Kind::kFailed) {
        Check(ev.failures >= opt_.max_attempts, "failed for good after max_attempts", ev.job_id);
        sh.final = true;
        sh.final_phase = dpw::JobPhase::kFailed;
      }
    }
  }

  void CheckInvariants() {
    const dpw::SchedulerCounts c = sched_->counts();
    Check(c.total() == static_cast<int64_t>(shadow_.size()), "counts sum to the jobs");
    Check(c.pending >= 0 && c.queued >= 0 && c.running >= 0 && c.done >= 0 && c.failed >= 0,
          "counts are not negative");
    dpw::SchedulerCounts by_phase;
    for (const auto& [id, sh] : shadow_) {
      const dpw::JobPhase ph = sched_->phase(id);
      switch (ph) {
        case dpw::JobPhase::kPending:
          ++by_phase.pending;
          break;
        case dpw::JobPhase::kQueued:
          ++by_phase.queued;
          break;
        case dpw::JobPhase::kRunning:
          ++by_phase.running;
          break;
        case dpw::JobPhase::kDone:
          ++by_phase.done;
          break;
        case dpw::JobPhase::kFailed:
          ++by_phase.failed;
          break;
      }
      if (sh.final) Check(ph == sh.final_phase, "done and failed are final", id);
      if (ph == dpw::JobPhase::kDone || ph == dpw::JobPhase::kFailed)
        Check(sh.final, "a job is final only through an event", id);
      Check(sched_->attempt(id) >= sh.attempt, "attempts never go back", id);
      Check(sched_->failures(id) <= opt_.max_attempts, "failures within max_attempts", id);
    }
    Check(by_phase.pending == c.pending && by_phase.queued == c.queued &&
              by_phase.running == c.running && by_phase.done == c.done &&
              by_phase.failed == c.failed,
          "counts match the phases");
    size_t on_workers = 0;
    for (const auto& [w, slots] : slots_) {
      const auto jobs = sched_->JobsOn(w);
      on_workers += jobs.size();
      Check(static_cast<int64_t>(jobs.size()) <=
                std::max<int64_t>(slots, 0) * (1 + opt_.queue_per_slot),
            "outstanding within a worker's credits", w);
    }
    Check(on_workers == sched_->Outstanding().size(), "every outstanding job is on a live worker");
    Check(static_cast<int64_t>(on_workers) == c.queued + c.running,
          "outstanding = queued + running");
  }

  FuzzedDataProvider& p_;
  dpw::SchedulerOptions opt_;
  std::unique_ptr<dpw::Scheduler> sched_;
  std::map<std::string, Shadow> shadow_;
  std::map<std::string, int64_t> slots_;  // live workers
  double now_ = 0;
  int steps_ = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider p(data, size);
  Driver(p).Run();
  return 0;
}
