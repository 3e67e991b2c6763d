// The worker's serving loop (the counterpart of the coordinator's SweepRunner): what it
// does on an assignment, a control message and a tick, over slot threads that run the
// attempts. DDS stays in the WorkerEdge; this class sees the project's own types.
#pragma once

#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "common/status.h"
#include "common/worker_info.h"
#include "worker/service/ack_tracker.h"
#include "worker/service/dds_edge.h"
#include "worker/service/task_queue.h"
#include "worker/service/worker_service.h"

namespace dpw {

// One serving worker. Not thread-safe (the slot threads are its own); not copyable.
class WorkerLoop {
 public:
  // Serves as `info` (its id, host, slots, …) through `edge`; starts opt.slots slots.
  WorkerLoop(WorkerEdge& edge, const WorkerOptions& opt, WorkerInfo info);
  // Stops (as Stop(false)) if Run has not.
  ~WorkerLoop();
  WorkerLoop(const WorkerLoop&) = delete;
  WorkerLoop& operator=(const WorkerLoop&) = delete;

  // Announces the worker, then waits for and handles events until `stop` becomes true, a
  // shutdown arrives or the edge fails; then stops. Returns the edge's first error (ok
  // on a clean stop).
  Status Run(const std::atomic<bool>& stop);

  // A decoded assignment arrived at `now` (seconds on a monotonic clock). A copy seen
  // before is acknowledged at once (the coordinator resends until it hears from the
  // attempt); a newer attempt of a held job supersedes the old one; a new one is queued.
  Status OnAssignment(AssignedJob job, double now);
  // An assignment that could not be decoded: reported failed.
  Status OnRejected(const RejectedJob& r);
  // A control message the edge passed on: a shutdown ends Run; a cancel stops the
  // attempts of that job assigned by the cancel's own participant.
  Status OnControl(const ControlMessage& c);
  // Sends the acknowledgements due at `now`, and the announcement once a second.
  Status OnTick(double now);
  // Returns the seconds from `now` until OnTick has something to do (at most 0.2).
  double NextTickIn(double now) const;
  // Returns true once a shutdown arrived.
  bool shutdown_requested() const { return shutdown_; }

  // Ends serving: running attempts stop after their current episode and report
  // interrupted, queued ones are reported interrupted, the slots are joined. Unless
  // `wait_for_readers` (stopped by a signal: the coordinator should get those reports),
  // publishing does not wait for the coordinator's readers. Idempotent.
  void Stop(bool wait_for_readers);

 private:
  WorkerEdge& edge_;
  WorkerOptions opt_;
  WorkerInfo info_;
  TaskQueue queue_;
  RecentSet seen_{1 << 16};
  AckTracker<std::shared_ptr<Task>> acks_;
  std::vector<std::thread> slots_;
  double last_status_ = -1e9;
  bool shutdown_ = false;
  bool stopped_ = false;
};

}  // namespace dpw
