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

#include "common/attempt_report.h"
#include "common/curve.h"
#include "common/job.h"
#include "common/status.h"
#include "common/worker_info.h"
#include "idl/protocol.h"

namespace dpw {

// Rows of one attempt, as received. `worker_id` is the worker whose participant wrote
// them (checked against its announcement, not taken on trust). Value type.
struct ChunkIn {
  std::string job_id, worker_id;
  int64_t attempt = 0, first = 0;
  std::vector<EpisodeStats> rows;  // episode numbers filled in from `first`
  bool last = false;               // ends a successful attempt, with:
  uint64_t digest = 0;
  double cpu_seconds = 0;
  // The job's checkpoint record at episode first + rows.size() (opaque here); empty in
  // most chunks. A record over kMaxCheckpointBytes is not copied: `checkpoint` stays
  // empty and `refused_checkpoint_bytes` tells its size.
  std::vector<uint8_t> checkpoint;
  uint64_t refused_checkpoint_bytes = 0;
};

// The largest checkpoint record the coordinator takes (and stores).
inline constexpr uint64_t kMaxCheckpointBytes = 64ull << 20;

// One report of an attempt (its end, or an acknowledgement) from worker `worker_id`,
// whose participant wrote it. Value type.
struct EndIn {
  std::string worker_id;
  AttemptReport report;
};

// Everything one Wait took. Value type.
struct EdgeEvents {
  std::vector<WorkerInfo> workers_up;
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
  // Returns this coordinator's participant GUID (hex): the only participant whose
  // assignments and control messages the workers it starts obey.
  const std::string& participant_guid() const { return guid_; }
  ~CoordinatorEdge();
  CoordinatorEdge(const CoordinatorEdge&) = delete;
  CoordinatorEdge& operator=(const CoordinatorEdge&) = delete;

  // Writes attempt `attempt` of `job` (id `job_id`) for `worker_id`, continuing from
  // `checkpoint` (a record; nullptr or empty: from episode 0); it leaves at the next
  // FlushAssignments. A write that times out is logged, not returned: the scheduler's
  // acknowledgement deadline resends or reassigns it. Errors: identifiers or values too
  // long for the protocol, the worker's writer not created.
  Status Assign(const std::string& job_id, int64_t attempt, const std::string& worker_id,
                const Job& job, const std::vector<uint8_t>* checkpoint = nullptr);
  // Sets the checkpoint policy every assignment carries: every `seconds` (0: none).
  void set_checkpoint_every(double seconds) { checkpoint_every_s_ = seconds; }
  // Sends the assignments written since the last call (one packet per worker, mostly).
  void FlushAssignments();
  // Asks `worker_id` to stop job `job_id`.
  Status Cancel(const std::string& worker_id, const std::string& job_id);
  // Asks `worker_id` (when empty: every worker that serves this coordinator alone) to
  // shut down.
  Status Shutdown(const std::string& worker_id);
  // Waits up to `timeout_s` for samples, then takes everything available into `events`.
  // A worker is reported up only once the writer of its assignments has matched its
  // reader, so that nothing assigned to it is written into the void. A worker id belongs
  // to the participant that first announced it; announcements of it from any other
  // participant, and chunks and statuses of it that another participant wrote, are
  // dropped (logged). Workers that serve another coordinator are not reported.
  Status Wait(double timeout_s, EdgeEvents* events);

 private:
  // The writer of one worker's assignments, in that worker's partition.
  struct Assignee {
    dds::Entity publisher;  // owns the writer
    dds_entity_t writer = 0;
    bool matched = false;
    WorkerInfo held;       // its latest announcement, until matched
    std::string participant;  // GUID of the participant that announced it
    dds_time_t since = 0;  // when the writer was made
    bool warned = false;   // that it has not matched for a while
  };

  CoordinatorEdge() = default;
  // Returns the assignee of `worker_id`, creating its writer when new.
  StatusOr<Assignee*> AssigneeOf(const std::string& worker_id);
  // Moves the held announcements of newly matched assignees into `ev`.
  void ReleaseMatched(EdgeEvents* ev);
  // Returns true iff worker `worker_id` was announced by the participant that wrote the
  // sample `info` of `reader`; logs (rate-limited) when not.
  bool FromItsWorker(dds_entity_t reader, const dds_sample_info_t& info,
                     const std::string& worker_id, const char* what);

  std::string id_;
  double checkpoint_every_s_ = 0;
  std::string guid_;       // this participant's
  std::string partition_;  // the service's
  dds::WriterOrigins origins_;
  int64_t dropped_ = 0;    // samples dropped for their origin (logged now and then)
  dds::Domain d_;
  dds::Entity control_w_, status_r_, chunk_r_, end_r_;
  dds::Entity waitset_, c_status_, c_chunk_, c_end_;
  std::map<std::string, Assignee> assignees_;  // by worker id; erased when it is lost
  // Lost workers' participants, by worker id: their late reports are still theirs.
  static constexpr size_t kMaxDeparted = 4096;
  std::map<std::string, std::string> departed_;
  size_t unmatched_ = 0;                       // assignees not matched yet
  std::vector<dds_entity_t> unflushed_;        // writers with assignments not yet sent
  std::set<std::string> refused_;              // workers with ids that cannot be addressed
};

}  // namespace dpw
