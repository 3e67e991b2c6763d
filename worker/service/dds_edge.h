// The worker's DDS edge: the only worker code that touches DDS types. Converts
// JobAssignment/Control samples to common types (validating them) and common types to
// WorkerStatus/CurveChunk/JobStatus samples.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/attempt_report.h"
#include "common/curve.h"
#include "common/job.h"
#include "common/status.h"
#include "common/worker_info.h"
#include "idl/protocol.h"

namespace dpw {

// A validated assignment. Value type.
struct AssignedJob {
  std::string job_id;
  std::string coordinator_id;
  std::string origin;  // GUID of the participant that wrote it
  int64_t attempt = 0;
  Job job;
  std::vector<uint8_t> checkpoint;  // empty: start at episode 0; else the record to resume
  double checkpoint_every_s = 0;    // checkpoint policy: every this many seconds (0: never)
};

// An assignment to this worker that could not be decoded; the worker reports it failed.
struct RejectedJob {
  std::string job_id, coordinator_id;
  int64_t attempt = 0;
  std::string error;
};

// A control message addressed to this worker. Value type.
struct ControlMessage {
  enum class Kind { kCancelJob, kShutdown };
  Kind kind;
  std::string job_id;
  std::string origin;  // GUID of the participant that wrote it
};

// The worker's participant, readers and writers. Publish* are thread-safe (DDS writers
// are); Wait is for the worker's main thread. Not copyable.
class WorkerEdge {
 public:
  // Joins the domain of `options` as worker `worker_id`. With `coordinator_guid` (hex),
  // Wait passes on only the assignments and control messages that participant wrote;
  // without, assignments from anyone in the partition and no shutdown.
  static StatusOr<std::unique_ptr<WorkerEdge>> Create(const dds::Options& options,
                                                     const std::string& worker_id,
                                                     const std::string& coordinator_guid = "");
  ~WorkerEdge();
  WorkerEdge(const WorkerEdge&) = delete;
  WorkerEdge& operator=(const WorkerEdge&) = delete;

  // Publishes the worker's status (keep-last 1, transient-local).
  Status PublishStatus(const WorkerInfo& a);
  // What ends a successful attempt, sent with its last chunk.
  struct Final {
    uint64_t digest = 0;
    double cpu_seconds = 0;
  };
  // Publishes episodes rows[0..n) of attempt `attempt` of `job_id`, rows[0] being
  // episode `first`; with `final`, the attempt is complete; with `checkpoint`, the chunk
  // carries the job's checkpoint record at episode first + n. Retries while the
  // coordinator's reader is full.
  Status PublishChunk(const AssignedJob& a, int64_t first, const EpisodeStats* rows, size_t n,
                      const Final* final = nullptr,
                      const std::vector<uint8_t>* checkpoint = nullptr);
  // Waits up to `timeout_s` until every chunk and report published so far is
  // acknowledged by the coordinator's reader: a report sent next cannot overtake them
  // (the coordinator takes the chunks it holds before the reports), and a worker that
  // leaves after it is not seen gone before its last reports. Gives up when stopping.
  void WaitReportsAcked(double timeout_s);
  // Publishes `report` (an attempt's end, or its acknowledgement) of an attempt assigned
  // by `coordinator_id`.
  Status PublishEnd(const std::string& coordinator_id, const AttemptReport& report);
  // Waits up to `timeout_s` for assignments or control messages for this worker, then
  // takes everything available: assignments to this worker, cancels addressed to it and
  // shutdowns addressed to it or to all, from the participants Create allows.
  Status Wait(double timeout_s, std::vector<AssignedJob>* jobs, std::vector<RejectedJob>* rejected,
              std::vector<ControlMessage>* controls);
  // Makes publishing give up instead of waiting for an unresponsive or departed reader
  // (on shutdown); a publish already waiting for its reader to match returns within 50 ms.
  void Stop();

 private:
  WorkerEdge() = default;
  Status Write(dds_entity_t writer, const void* sample, bool one_shot);
  // Waits up to `timeout_s` until `writer` has a matched reader (the coordinator's).
  bool WaitMatched(dds_entity_t writer, double timeout_s);

  std::string worker_id_;
  std::string coordinator_guid_;  // empty: any coordinator
  dds::WriterOrigins origins_;    // used by Wait only
  std::atomic<bool> stopping_{false};
  dds::Domain d_;
  dds::Entity assign_sub_;  // the subscriber of this worker's own partition
  dds::Entity status_w_, chunk_w_, end_w_, assign_r_, control_r_;
  dds::Entity waitset_, assign_cond_, control_cond_;
};

}  // namespace dpw
