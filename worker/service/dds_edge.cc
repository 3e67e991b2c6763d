#include "worker/service/dds_edge.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <thread>

#include "worker/service/assignment_decode.h"

namespace dpw {

WorkerEdge::~WorkerEdge() = default;

StatusOr<std::unique_ptr<WorkerEdge>> WorkerEdge::Create(const dds::Options& options,
                                                         const std::string& worker_id,
                                                         const std::string& coordinator_guid) {
  std::unique_ptr<WorkerEdge> e(new WorkerEdge());
  e->worker_id_ = worker_id;
  e->coordinator_guid_ = coordinator_guid;
  Status st = dds::CreateDomain(options, &e->d_);
  if (!st.ok()) return st;
  struct W {
    dds::Entity* slot;
    dds_entity_t topic;
    bool writer;
  };
  for (const W& w :
       {W{&e->status_w_, e->d_.worker_status.get(), true},
        W{&e->chunk_w_, e->d_.curve_chunk.get(), true}, W{&e->end_w_, e->d_.job_status.get(), true},
        W{&e->control_r_, e->d_.control.get(), false}}) {
    auto ent = w.writer ? dds::CreateWriter(e->d_, w.topic) : dds::CreateReader(e->d_, w.topic);
    if (!ent.ok()) return ent.status();
    *w.slot = dds::Entity(*ent);
  }
  // Assignments come in this worker's own partition.
  auto part = dds::WorkerPartitionOf(options.partition, worker_id);
  if (!part.ok()) return part.status();
  auto reader = dds::CreateInPartition(e->d_, e->d_.job_assignment.get(), /*writer=*/false, *part,
                                       &e->assign_sub_);
  if (!reader.ok()) return reader.status();
  e->assign_r_ = dds::Entity(*reader);
  const dds_entity_t ws = dds_create_waitset(e->d_.participant.get());
  if (ws < 0) return dds::DdsError("creating waitset", ws);
  e->waitset_ = dds::Entity(ws);
  const dds_entity_t c1 = dds_create_readcondition(e->assign_r_.get(), DDS_ANY_STATE);
  const dds_entity_t c2 = dds_create_readcondition(e->control_r_.get(), DDS_ANY_STATE);
  if (c1 < 0 || c2 < 0) return dds::DdsError("creating read conditions", c1 < 0 ? c1 : c2);
  e->assign_cond_ = dds::Entity(c1);
  e->control_cond_ = dds::Entity(c2);
  for (dds_entity_t c : {c1, c2}) {
    const dds_return_t rc = dds_waitset_attach(ws, c, c);
    if (rc < 0) return dds::DdsError("attaching to waitset", rc);
  }
  return e;
}

bool WorkerEdge::WaitMatched(dds_entity_t writer, double timeout_s) {
  dds_publication_matched_status_t st;
  if (dds_get_publication_matched_status(writer, &st) == DDS_RETCODE_OK && st.current_count > 0)
    return true;
  dds::Entity ws(dds_create_waitset(d_.participant.get()));
  if (ws.get() < 0 || dds_set_status_mask(writer, DDS_PUBLICATION_MATCHED_STATUS) < 0 ||
      dds_waitset_attach(ws.get(), writer, writer) < 0)
    return false;
  const dds_time_t deadline = dds_time() + static_cast<dds_duration_t>(timeout_s * 1e9);
  while (dds_time() < deadline && !stopping_.load()) {
    if (dds_get_publication_matched_status(writer, &st) == DDS_RETCODE_OK && st.current_count > 0)
      return true;
    // In slices, so that Stop() is seen.
    dds_waitset_wait_until(ws.get(), nullptr, 0, std::min(deadline, dds_time() + DDS_MSECS(50)));
  }
  return false;
}

Status WorkerEdge::Write(dds_entity_t writer, const void* sample, bool one_shot) {
  // Results written before discovery has matched the coordinator's reader would be lost.
  if (writer != status_w_.get() && !stopping_.load()) WaitMatched(writer, 10.0);
  // Wait out a coordinator that died (until its lease expires), not a stopping worker.
  return dds::Write(writer, sample, one_shot, DDS_SECS(60), &stopping_);
}

void WorkerEdge::Stop() { stopping_.store(true); }

void WorkerEdge::WaitReportsAcked(double timeout_s) {
  const dds_time_t deadline = dds_time() + static_cast<dds_duration_t>(timeout_s * 1e9);
  for (dds_entity_t w : {chunk_w_.get(), end_w_.get()}) {
    // In slices, so that Stop() is seen.
    while (!stopping_.load() && dds_time() < deadline) {
      if (dds_wait_for_acks(w, DDS_MSECS(50)) != DDS_RETCODE_TIMEOUT) break;
    }
  }
}

Status WorkerEdge::PublishStatus(const WorkerInfo& a) {
  dpw_idl_WorkerStatus s{};
  if (!dds::CopyBounded(a.worker_id, s.worker_id, sizeof s.worker_id) ||
      !dds::CopyBounded(a.host.substr(0, sizeof s.host - 1), s.host, sizeof s.host) ||
      !dds::CopyBounded(a.version.substr(0, sizeof s.version - 1), s.version, sizeof s.version))
    return Status::InvalidArgument("worker id too long: " + a.worker_id);
  if (!dds::CopyBounded(a.serves, s.serves, sizeof s.serves))
    return Status::InvalidArgument("coordinator id too long for the protocol");
  s.pid = static_cast<int32_t>(a.pid);
  s.slots = static_cast<int32_t>(a.slots);
  s.busy = static_cast<int32_t>(a.busy);
  s.queued = static_cast<int32_t>(a.queued);
  s.jobs_done = a.jobs_done;
  return Write(status_w_.get(), &s, false);
}

Status WorkerEdge::PublishChunk(const AssignedJob& a, int64_t first, const EpisodeStats* rows,
                                size_t n, const Final* final,
                                const std::vector<uint8_t>* checkpoint) {
  std::vector<dpw_idl_EpisodeRow> buf(n);
  for (size_t i = 0; i < n; ++i) {
    buf[i].train_return = rows[i].train_return;
    buf[i].test_return = rows[i].test_return;
    buf[i].steps = rows[i].steps;
    buf[i].n_states = rows[i].n_states;
    buf[i].n_actions = rows[i].n_actions;
  }
  dpw_idl_CurveChunk c{};
  dds::CopyBounded(a.job_id, c.job_id, sizeof c.job_id);
  dds::CopyBounded(worker_id_, c.worker_id, sizeof c.worker_id);
  dds::CopyBounded(a.coordinator_id, c.coordinator_id, sizeof c.coordinator_id);
  c.attempt = static_cast<uint32_t>(a.attempt);
  c.first_episode = first;
  c.rows._length = c.rows._maximum = static_cast<uint32_t>(n);
  c.rows._buffer = buf.data();
  c.rows._release = false;
  if (checkpoint && !checkpoint->empty()) {
    c.checkpoint._length = c.checkpoint._maximum = static_cast<uint32_t>(checkpoint->size());
    c.checkpoint._buffer = const_cast<uint8_t*>(checkpoint->data());
    c.checkpoint._release = false;
  }
  c.last = final != nullptr;
  if (final) {
    c.curve_digest = final->digest;
    c.cpu_seconds = final->cpu_seconds;
  }
  return Write(chunk_w_.get(), &c, true);
}

Status WorkerEdge::PublishEnd(const std::string& coordinator_id, const AttemptReport& r) {
  dpw_idl_JobStatus s{};
  dds::CopyBounded(r.job_id, s.job_id, sizeof s.job_id);
  dds::CopyBounded(worker_id_, s.worker_id, sizeof s.worker_id);
  dds::CopyBounded(coordinator_id, s.coordinator_id, sizeof s.coordinator_id);
  dds::CopyBounded(r.error.substr(0, sizeof s.error - 1), s.error, sizeof s.error);
  s.attempt = static_cast<uint32_t>(r.attempt);
  switch (r.kind) {
    case AttemptKind::kDone: s.state = dpw_idl_JOB_DONE; break;
    case AttemptKind::kFailed: s.state = dpw_idl_JOB_FAILED; break;
    case AttemptKind::kInterrupted: s.state = dpw_idl_JOB_INTERRUPTED; break;
    case AttemptKind::kAccepted: s.state = dpw_idl_JOB_RUNNING; break;
  }
  s.episodes_done = r.episodes;
  s.cpu_seconds = r.cpu_seconds;
  s.curve_digest = r.digest;
  return Write(end_w_.get(), &s, true);
}

Status WorkerEdge::Wait(double timeout_s, std::vector<AssignedJob>* jobs,
                        std::vector<RejectedJob>* rejected, std::vector<ControlMessage>* controls) {
  const dds_return_t n = dds_waitset_wait(waitset_.get(), nullptr, 0,
                                          static_cast<dds_duration_t>(timeout_s * 1e9));
  if (n < 0) return dds::DdsError("waiting", n);
  origins_.Learn(assign_r_.get());
  origins_.Learn(control_r_.get());
  Status st = dds::TakeAll<dpw_idl_JobAssignment>(
      assign_r_.get(), "assignments", [&](const dpw_idl_JobAssignment& a, const dds_sample_info_t& info) {
        if (!info.valid_data || worker_id_ != a.worker_id) return;  // someone else's
        std::string origin = origins_.Of(assign_r_.get(), info.publication_handle);
        if (origin.empty() || (!coordinator_guid_.empty() && origin != coordinator_guid_))
          return;  // not from the coordinator this worker serves: not even answered
        auto job = DecodeJob(a);
        if (job.ok() && !(a.checkpoint_every_s >= 0 && a.checkpoint_every_s <= 1e9)) {
          rejected->push_back(
              {a.job_id, a.coordinator_id, a.attempt,
               "malformed assignment: checkpoint_every_s " + std::to_string(a.checkpoint_every_s)});
        } else if (job.ok()) {
          AssignedJob got;
          got.job_id = a.job_id;
          got.coordinator_id = a.coordinator_id;
          got.origin = std::move(origin);
          got.attempt = a.attempt;
          got.job = std::move(job).value();
          got.checkpoint.assign(a.checkpoint._buffer, a.checkpoint._buffer + a.checkpoint._length);
          got.checkpoint_every_s = a.checkpoint_every_s;
          jobs->push_back(std::move(got));
        } else {
          rejected->push_back({a.job_id, a.coordinator_id, a.attempt,
                               "malformed assignment: " + job.status().message()});
        }
      });
  if (!st.ok()) return st;
  return dds::TakeAll<dpw_idl_Control>(
      control_r_.get(), "control messages", [&](const dpw_idl_Control& c, const dds_sample_info_t& info) {
        if (!info.valid_data) return;
        const bool shutdown = c.command == dpw_idl_CONTROL_SHUTDOWN;
        // A cancel names this worker; a shutdown this worker or none (every worker of the
        // coordinator that sends it), and only a bound worker takes one, from its coordinator.
        if (shutdown ? (c.worker_id[0] != '\0' && worker_id_ != c.worker_id) || coordinator_guid_.empty()
                     : worker_id_ != c.worker_id)
          return;
        std::string origin = origins_.Of(control_r_.get(), info.publication_handle);
        if (origin.empty() || (!coordinator_guid_.empty() && origin != coordinator_guid_)) return;
        controls->push_back({shutdown ? ControlMessage::Kind::kShutdown
                                      : ControlMessage::Kind::kCancelJob,
                             c.job_id, std::move(origin)});
      });
}

}  // namespace dpw
