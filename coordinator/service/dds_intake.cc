#include "coordinator/service/dds_intake.h"

#include <cstdint>
#include <cstring>

namespace dpw {
ChunkIn ChunkFromSample(const dpw_idl_CurveChunk& c) {
  ChunkIn in;
  in.job_id = c.job_id;
  in.worker_id = c.worker_id;
  in.attempt = c.attempt;
  in.first = c.first_episode;
  in.last = c.last;
  in.digest = c.curve_digest;
  in.cpu_seconds = c.cpu_seconds;
  if (c.checkpoint._length > kMaxCheckpointBytes)
    in.refused_checkpoint_bytes = c.checkpoint._length;
  else if (c.checkpoint._length > 0)
    in.checkpoint.assign(c.checkpoint._buffer, c.checkpoint._buffer + c.checkpoint._length);
  in.rows.resize(c.rows._length);
  for (uint32_t i = 0; i < c.rows._length; ++i) {
    const dpw_idl_EpisodeRow& r = c.rows._buffer[i];
    EpisodeStats& e = in.rows[i];
    // Modular, not signed overflow, for a hostile first_episode (the scheduler rejects it).
    e.episode = static_cast<int64_t>(static_cast<uint64_t>(c.first_episode) + i);
    e.train_return = r.train_return;
    e.test_return = r.test_return;
    e.steps = r.steps;
    e.n_states = r.n_states;
    e.n_actions = r.n_actions;
  }
  return in;
}

EndIn EndFromSample(const dpw_idl_JobStatus& s) {
  EndIn e;
  e.worker_id = s.worker_id;
  AttemptReport& r = e.report;
  r.job_id = s.job_id;
  r.error = s.error;
  r.attempt = s.attempt;
  r.episodes = s.episodes_done;
  r.cpu_seconds = s.cpu_seconds;
  r.digest = s.curve_digest;
  switch (dds::RawEnum(s.state)) {
    case dpw_idl_JOB_DONE: r.kind = AttemptKind::kDone; break;
    case dpw_idl_JOB_FAILED: r.kind = AttemptKind::kFailed; break;
    case dpw_idl_JOB_INTERRUPTED: r.kind = AttemptKind::kInterrupted; break;
    default: r.kind = AttemptKind::kAccepted; break;  // JOB_RUNNING: the worker holds it
  }
  return e;
}

WorkerInfo WorkerFromSample(const dpw_idl_WorkerStatus& s) {
  WorkerInfo u;
  u.worker_id = s.worker_id;
  u.host = s.host;
  u.version = s.version;
  u.serves = s.serves;
  u.pid = s.pid;
  u.slots = s.slots;
  u.busy = s.busy;
  u.queued = s.queued;
  u.jobs_done = s.jobs_done;
  return u;
}

}  // namespace dpw
