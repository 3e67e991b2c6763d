#include "worker/service/worker_loop.h"

#include <algorithm>
#include <chrono>

#include <spdlog/spdlog.h>

#include "common/heartbeat.h"
#include "worker/service/run_attempt.h"

namespace dpw {
namespace {

// Seconds on a monotonic clock.
double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// The report that `task`'s attempt ended without running to its end.
AttemptReport Interrupted(const Task& t, const char* why) {
  AttemptReport r;
  r.job_id = t.a.job_id;
  r.attempt = t.a.attempt;
  r.kind = AttemptKind::kInterrupted;
  r.error = why;
  return r;
}

}  // namespace

WorkerLoop::WorkerLoop(WorkerEdge& edge, const WorkerOptions& opt, WorkerInfo info)
    : edge_(edge), opt_(opt), info_(std::move(info)) {
  for (int64_t i = 0; i < opt_.slots; ++i) {
    slots_.emplace_back([this] {
      while (auto t = queue_.Pop()) {
        RunAttempt(edge_, opt_, *t);
        queue_.Finished(t.get());
      }
    });
  }
}

WorkerLoop::~WorkerLoop() { Stop(false); }

Status WorkerLoop::OnAssignment(AssignedJob j, double now) {
  if (!seen_.Insert(j.origin + "/" + j.coordinator_id + "/" + j.job_id + "#" +
                    std::to_string(j.attempt))) {
    AttemptReport ack;
    ack.job_id = j.job_id;
    ack.attempt = j.attempt;
    return edge_.PublishEnd(j.coordinator_id, ack);
  }
  // A newer attempt of a job this worker holds supersedes the old one.
  for (const auto& t : queue_.Cancel(j.job_id, j.origin)) {
    t->reported = true;
    if (Status st = edge_.PublishEnd(t->a.coordinator_id, Interrupted(*t, "superseded")); !st.ok())
      return st;
  }
  auto t = std::make_shared<Task>();
  t->a = std::move(j);
  acks_.Arrived(t, now);
  queue_.Push(std::move(t));
  return Status::Ok();
}

Status WorkerLoop::OnRejected(const RejectedJob& r) {
  spdlog::warn("job {} attempt {}: {}", r.job_id, r.attempt, r.error);
  AttemptReport end;
  end.job_id = r.job_id;
  end.attempt = r.attempt;
  end.kind = AttemptKind::kFailed;
  end.error = r.error;
  return edge_.PublishEnd(r.coordinator_id, end);
}

Status WorkerLoop::OnControl(const ControlMessage& c) {
  if (c.kind == ControlMessage::Kind::kShutdown) {
    shutdown_ = true;
    return Status::Ok();
  }
  for (const auto& t : queue_.Cancel(c.job_id, c.origin)) {
    t->reported = true;
    if (Status st = edge_.PublishEnd(t->a.coordinator_id, Interrupted(*t, "cancelled")); !st.ok())
      spdlog::warn("job {}: reporting its cancellation: {}", t->a.job_id, st.message());
  }
  return Status::Ok();
}

Status WorkerLoop::OnTick(double now) {
  for (const auto& t : acks_.Due(now, [](const std::shared_ptr<Task>& t) { return t->reported.load(); })) {
    AttemptReport ack;
    ack.job_id = t->a.job_id;
    ack.attempt = t->a.attempt;
    if (Status st = edge_.PublishEnd(t->a.coordinator_id, ack); !st.ok()) return st;
  }
  // Once a second: the coordinator keeps its own account of what each worker holds,
  // and the lease, not this sample, tells it the worker is alive.
  if (now - last_status_ >= 1.0) {
    queue_.Counts(&info_.busy, &info_.queued, &info_.jobs_done);
    last_status_ = now;
    return edge_.PublishStatus(info_);
  }
  return Status::Ok();
}

double WorkerLoop::NextTickIn(double now) const {
  return std::clamp(std::min(acks_.NextDueIn(now), last_status_ + 1.0 - now), 0.0, 0.2);
}

Status WorkerLoop::Run(const std::atomic<bool>& stop) {
  Status st = OnTick(Now());  // the first announcement
  spdlog::info("worker {} serving with {} slot(s){}", info_.worker_id, opt_.slots,
               info_.serves.empty() ? "" : " for coordinator " + info_.serves);
  Heartbeat heartbeat(opt_.heartbeat);
  bool heartbeat_warned = false;
  while (st.ok() && !stop.load() && !shutdown_) {
    if (Status hb = heartbeat.Beat(); !hb.ok() && !heartbeat_warned) {
      spdlog::warn("{}", hb.message());
      heartbeat_warned = true;
    }
    std::vector<AssignedJob> jobs;
    std::vector<RejectedJob> rejected;
    std::vector<ControlMessage> controls;
    st = edge_.Wait(NextTickIn(Now()), &jobs, &rejected, &controls);
    if (!st.ok()) break;
    for (const auto& r : rejected)
      if (st.ok()) st = OnRejected(r);
    for (const auto& c : controls)
      if (st.ok()) st = OnControl(c);
    const double now = Now();
    for (auto& j : jobs)
      if (st.ok()) st = OnAssignment(std::move(j), now);
    if (st.ok()) st = OnTick(Now());
  }
  // Stopped by a signal, the worker waits for the coordinator to take its last reports;
  // told to shut down (the coordinator has made its store final and is leaving) or after
  // a DDS error, it does not wait for readers.
  Stop(/*wait_for_readers=*/stop.load() && st.ok() && !shutdown_);
  spdlog::info("worker {} stopped", info_.worker_id);
  return st;
}

void WorkerLoop::Stop(bool wait_for_readers) {
  if (stopped_) return;
  stopped_ = true;
  if (!wait_for_readers) edge_.Stop();
  for (const auto& t : queue_.Close()) {
    if (Status st = edge_.PublishEnd(t->a.coordinator_id, Interrupted(*t, "worker stopping"));
        !st.ok())
      spdlog::debug("job {}: reporting it interrupted: {}", t->a.job_id, st.message());
  }
  for (auto& th : slots_) th.join();
  // The coordinator must hold the last reports before it sees this worker leave: else it
  // could count a job that was interrupted (with a final checkpoint) as lost with it.
  if (wait_for_readers) edge_.WaitReportsAcked(5.0);
}

}  // namespace dpw
