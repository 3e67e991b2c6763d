// The coordinator's DDS edge: the only coordinator code that touches DDS types.
// Converts WorkerStatus/CurveChunk/JobStatus samples to common types and Jobs to
// JobAssignment samples.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "common/curve.h"
#include "common/job.h"
#include "common/status.h"
#include "idl/protocol.h"

namespace dpw {

// A live worker's announcement. Value type.
struct WorkerUpdate {
  std::string worker_id, host, version;
  int64_t pid = 0, slots = 0, busy = 0, queued = 0;
  uint64_t jobs_done = 0;
};

// Rows of one attempt, as received. Value type.
struct ChunkIn {
  std::string job_id, worker_id;
  int64_t attempt = 0, first = 0;
  std::vector<EpisodeStats> rows;  // episode numbers filled in from `first`
  bool last = false;               // ends a successful attempt, with:
  uint64_t digest = 0;
  double cpu_seconds = 0;
};

// The end of one attempt, as reported. Value type.
struct EndIn {
  enum class Kind { kDone, kFailed, kInterrupted, kAccepted };
  std::string job_id, worker_id, error;
  int64_t attempt = 0, episodes_done = 0;
  Kind kind = Kind::kDone;
  double cpu_seconds = 0;
  uint64_t digest = 0;
};

// Everything one Wait took. Value type.
struct EdgeEvents {
  std::vector<WorkerUpdate> workers_up;
  std::vector<std::string> workers_lost;
  std::vector<ChunkIn> chunks;
  std::vector<EndIn> ends;
  bool empty() const { return workers_up.empty() && workers_lost.empty() && chunks.empty() && ends.empty(); }
};

// The coordinator's participant, readers and writers. Not thread-safe; not copyable.
class CoordinatorEdge {
 public:
  // Joins the domain of `options` as coordinator `coordinator_id`.
  static StatusOr<std::unique_ptr<CoordinatorEdge>> Create(const dds::Options& options,
                                                          const std::string& coordinator_id);
  ~CoordinatorEdge();
  CoordinatorEdge(const CoordinatorEdge&) = delete;
  CoordinatorEdge& operator=(const CoordinatorEdge&) = delete;

  // Writes attempt `attempt` of `job` (id `job_id`) for `worker_id`; it leaves at the next
  // FlushAssignments.
  Status Assign(const std::string& job_id, int64_t attempt, const std::string& worker_id,
                const Job& job);
  // Sends the assignments written since the last call (one packet per worker, mostly).
  void FlushAssignments();
  // Asks `worker_id` to stop job `job_id`.
  Status Cancel(const std::string& worker_id, const std::string& job_id);
  // Asks `worker_id` (every worker when empty) to shut down.
  Status Shutdown(const std::string& worker_id);
  // Waits up to `timeout_s` for samples, then takes everything available into `events`.
  // A worker is reported up only once the writer of its assignments has matched its
  // reader, so that nothing assigned to it is written into the void.
  Status Wait(double timeout_s, EdgeEvents* events);

 private:
  // The writer of one worker's assignments, in that worker's partition.
  struct Assignee {
    dds::Entity publisher;  // owns the writer
    dds_entity_t writer = 0;
    bool matched = false;
    WorkerUpdate held;     // its latest announcement, until matched
    dds_time_t since = 0;  // when the writer was made
    bool warned = false;   // that it has not matched for a while
  };

  CoordinatorEdge() = default;
  // Returns the assignee of `worker_id`, creating its writer when new.
  StatusOr<Assignee*> AssigneeOf(const std::string& worker_id);
  // Moves the held announcements of newly matched assignees into `ev`.
  void ReleaseMatched(EdgeEvents* ev);

  std::string id_;
  std::string partition_;  // the service's
  dds::Domain d_;
  dds::Entity control_w_, status_r_, chunk_r_, end_r_;
  dds::Entity waitset_, c_status_, c_chunk_, c_end_;
  std::map<std::string, Assignee> assignees_;  // by worker id; erased when it is lost
  size_t unmatched_ = 0;                       // assignees not matched yet
  std::vector<dds_entity_t> unflushed_;        // writers with assignments not yet sent
  std::set<std::string> refused_;              // workers with ids that cannot be addressed
};

}  // namespace dpw
