#include "coordinator/service/dds_edge.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <spdlog/spdlog.h>

#include "coordinator/service/dds_intake.h"

namespace dpw {

CoordinatorEdge::~CoordinatorEdge() = default;

StatusOr<std::unique_ptr<CoordinatorEdge>> CoordinatorEdge::Create(const dds::Options& options,
                                                                   const std::string& id) {
  std::unique_ptr<CoordinatorEdge> e(new CoordinatorEdge());
  e->id_ = id;
  e->partition_ = options.partition;
  Status st = dds::CreateDomain(options, &e->d_);
  if (!st.ok()) return st;
  auto guid = dds::ParticipantGuidOf(e->d_.participant.get());
  if (!guid.ok()) return guid.status();
  e->guid_ = *guid;
  struct E {
    dds::Entity* slot;
    dds_entity_t topic;
    bool writer;
  };
  for (const E& x : {E{&e->control_w_, e->d_.control.get(), true},
                     E{&e->status_r_, e->d_.worker_status.get(), false},
                     E{&e->chunk_r_, e->d_.curve_chunk.get(), false},
                     E{&e->end_r_, e->d_.job_status.get(), false}}) {
    auto ent = x.writer ? dds::CreateWriter(e->d_, x.topic) : dds::CreateReader(e->d_, x.topic);
    if (!ent.ok()) return ent.status();
    *x.slot = dds::Entity(*ent);
  }
  const dds_entity_t ws = dds_create_waitset(e->d_.participant.get());
  if (ws < 0) return dds::DdsError("creating waitset", ws);
  e->waitset_ = dds::Entity(ws);
  dds::Entity* conds[] = {&e->c_status_, &e->c_chunk_, &e->c_end_};
  dds_entity_t readers[] = {e->status_r_.get(), e->chunk_r_.get(), e->end_r_.get()};
  for (int i = 0; i < 3; ++i) {
    const dds_entity_t c = dds_create_readcondition(readers[i], DDS_ANY_STATE);
    if (c < 0) return dds::DdsError("creating read condition", c);
    *conds[i] = dds::Entity(c);
    const dds_return_t rc = dds_waitset_attach(ws, c, c);
    if (rc < 0) return dds::DdsError("attaching to waitset", rc);
  }
  return e;
}

StatusOr<CoordinatorEdge::Assignee*> CoordinatorEdge::AssigneeOf(const std::string& worker_id) {
  auto it = assignees_.find(worker_id);
  if (it != assignees_.end()) return &it->second;
  auto part = dds::WorkerPartitionOf(partition_, worker_id);
  if (!part.ok()) return part.status();
  Assignee a;
  auto w =
      dds::CreateInPartition(d_, d_.job_assignment.get(), /*writer=*/true, *part, &a.publisher);
  if (!w.ok()) return w.status();
  a.writer = *w;
  a.since = dds_time();
  // Wake the waitset when it matches (see ReleaseMatched).
  dds_return_t rc = dds_set_status_mask(a.writer, DDS_PUBLICATION_MATCHED_STATUS);
  if (rc >= 0) rc = dds_waitset_attach(waitset_.get(), a.writer, a.writer);
  if (rc < 0) return dds::DdsError("watching the assignment writer of " + worker_id, rc);
  ++unmatched_;
  return &assignees_.emplace(worker_id, std::move(a)).first->second;
}

void CoordinatorEdge::ReleaseMatched(EdgeEvents* ev) {
  if (unmatched_ == 0) return;  // the common case, every loop iteration
  for (auto& [id, a] : assignees_) {
    if (a.matched) continue;
    dds_publication_matched_status_t st;
    if (dds_get_publication_matched_status(a.writer, &st) != DDS_RETCODE_OK ||
        st.current_count == 0) {
      if (!a.warned && !a.held.worker_id.empty() && dds_time() - a.since > DDS_SECS(5)) {
        a.warned = true;
        spdlog::warn(
            "worker {} (version {}) is not used: it announced itself, but no reader of "
            "assignments in its partition matched within 5 s (an older dpw-worker?)",
            id, a.held.version);
      }
      continue;
    }
    a.matched = true;
    --unmatched_;
    dds_waitset_detach(waitset_.get(), a.writer);
    if (!a.held.worker_id.empty()) ev->workers_up.push_back(std::move(a.held));
  }
}

Status CoordinatorEdge::Assign(const std::string& job_id, int64_t attempt,
                               const std::string& worker_id, const Job& job,
                               const std::vector<uint8_t>* checkpoint) {
  std::vector<dpw_idl_Param> params;
  params.reserve(job.params.values().size());
  for (const auto& [name, v] : job.params.values()) {
    dpw_idl_Param p{};
    if (!dds::CopyBounded(name, p.name, sizeof p.name))
      return Status::InvalidArgument("parameter name too long for the protocol: " + name);
    if (const auto* i = std::get_if<int64_t>(&v)) {
      p.kind = dpw_idl_PARAM_INT;
      p.int_value = *i;
    } else if (const auto* d = std::get_if<double>(&v)) {
      p.kind = dpw_idl_PARAM_REAL;
      p.real_value = *d;
    } else {
      p.kind = dpw_idl_PARAM_STRING;
      if (!dds::CopyBounded(std::get<std::string>(v), p.string_value, sizeof p.string_value))
        return Status::InvalidArgument("value of " + name + " too long for the protocol");
    }
    params.push_back(p);
  }
  dpw_idl_JobAssignment a{};
  if (!dds::CopyBounded(job_id, a.job_id, sizeof a.job_id) ||
      !dds::CopyBounded(worker_id, a.worker_id, sizeof a.worker_id) ||
      !dds::CopyBounded(id_, a.coordinator_id, sizeof a.coordinator_id) ||
      !dds::CopyBounded(job.task, a.task, sizeof a.task))
    return Status::InvalidArgument("identifier too long for the protocol");
  a.attempt = static_cast<uint32_t>(attempt);
  a.params._length = a.params._maximum = static_cast<uint32_t>(params.size());
  a.params._buffer = params.data();
  a.params._release = false;
  a.seed = job.seed;
  a.episodes = job.episodes;
  a.checkpoint_every_s = checkpoint_every_s_;
  if (checkpoint && !checkpoint->empty()) {
    a.checkpoint._length = a.checkpoint._maximum = static_cast<uint32_t>(checkpoint->size());
    a.checkpoint._buffer = const_cast<uint8_t*>(checkpoint->data());
    a.checkpoint._release = false;
  }
  auto to = AssigneeOf(worker_id);
  if (!to.ok()) return to.status();
  // A worker that died and has not expired yet may hold the writer up for a while.
  // Sent by FlushAssignments, with the others of the same burst to the same worker.
  const dds_entity_t w = (*to)->writer;
  if (std::find(unflushed_.begin(), unflushed_.end(), w) == unflushed_.end())
    unflushed_.push_back(w);
  // Delivery is confirmed by the worker's acknowledgement, and the scheduler resends or
  // reassigns what stays unacknowledged: a write that cannot complete in time (the
  // worker's reader too slow or gone, the writer's history full) is not the sweep's end.
  if (Status st = dds::Write(w, &a, /*one_shot=*/true, DDS_SECS(10), nullptr, /*flush=*/false);
      !st.ok())
    spdlog::warn("job {} to worker {}: {}; resent or reassigned unless acknowledged", job_id,
                 worker_id, st.message());
  return Status::Ok();
}

void CoordinatorEdge::FlushAssignments() {
  for (dds_entity_t w : unflushed_) dds_write_flush(w);  // returns nothing in Cyclone 0.10
  unflushed_.clear();
}

Status CoordinatorEdge::Cancel(const std::string& worker_id, const std::string& job_id) {
  dpw_idl_Control c{};
  c.command = dpw_idl_CONTROL_CANCEL_JOB;
  dds::CopyBounded(worker_id, c.worker_id, sizeof c.worker_id);
  dds::CopyBounded(job_id, c.job_id, sizeof c.job_id);
  return dds::Write(control_w_.get(), &c, /*one_shot=*/false, DDS_SECS(1));
}

Status CoordinatorEdge::Shutdown(const std::string& worker_id) {
  dpw_idl_Control c{};
  c.command = dpw_idl_CONTROL_SHUTDOWN;
  dds::CopyBounded(worker_id, c.worker_id, sizeof c.worker_id);
  return dds::Write(control_w_.get(), &c, /*one_shot=*/false, DDS_SECS(1));
}

bool CoordinatorEdge::FromItsWorker(dds_entity_t reader, const dds_sample_info_t& info,
                                    const std::string& worker_id, const char* what) {
  auto it = assignees_.find(worker_id);
  const std::string origin = origins_.Of(reader, info.publication_handle);
  if (it != assignees_.end() && !origin.empty() && origin == it->second.participant) return true;
  // A worker that has just left: its last reports (an interrupted job's status, taken in
  // the same wake-up as its departure) still come from the participant it was bound to.
  if (it == assignees_.end() && !origin.empty()) {
    auto gone = departed_.find(worker_id);
    if (gone != departed_.end() && gone->second == origin) return true;
  }
  // 1, 2, 4, 8, …: an attack is visible in the log without flooding it.
  ++dropped_;
  if (dropped_ & (dropped_ - 1)) return false;
  spdlog::warn("dropped {} sample(s) in all; the latest, a {} naming worker {}, was written by "
               "participant {}, which {}",
               dropped_, what, worker_id.substr(0, 128), origin.empty() ? "(unknown)" : origin,
               it == assignees_.end() ? "announced no such worker" : "did not announce that worker");
  return false;
}

Status CoordinatorEdge::Wait(double timeout_s, EdgeEvents* ev) {
  const dds_return_t n = dds_waitset_wait(waitset_.get(), nullptr, 0,
                                          static_cast<dds_duration_t>(timeout_s * 1e9));
  if (n < 0) return dds::DdsError("waiting", n);
  for (const dds::Entity* r : {&status_r_, &chunk_r_, &end_r_}) origins_.Learn(r->get());
  Status st = dds::TakeAll<dpw_idl_WorkerStatus>(
      status_r_.get(), "worker status", [&](const dpw_idl_WorkerStatus& s, const dds_sample_info_t& info) {
        const std::string origin = origins_.Of(status_r_.get(), info.publication_handle);
        auto known = assignees_.find(s.worker_id);
        if (info.instance_state != DDS_IST_ALIVE) {
          if (known == assignees_.end()) return;
          // Only the worker's own participant, or DDS noticing it is gone (its writer no
          // longer known), ends it: a stranger's dispose does not.
          if (!origin.empty() && origin != known->second.participant) {
            FromItsWorker(status_r_.get(), info, s.worker_id, "disposal");
            return;
          }
          ev->workers_lost.push_back(s.worker_id);  // key fields are valid in invalid samples
          dds_waitset_detach(waitset_.get(), known->second.writer);
          if (!known->second.matched) --unmatched_;
          if (departed_.size() >= kMaxDeparted) departed_.clear();
          departed_[known->first] = known->second.participant;
          assignees_.erase(known);
          return;
        }
        if (!info.valid_data) return;
        if (s.serves[0] != '\0' && id_ != s.serves) return;  // another coordinator's worker
        if (origin.empty()) return;  // its writer already gone
        if (known != assignees_.end() && known->second.participant != origin) {
          FromItsWorker(status_r_.get(), info, s.worker_id, "worker announcement");
          return;
        }
        departed_.erase(s.worker_id);  // back (or new): bound by its assignee again
        auto to = AssigneeOf(s.worker_id);
        if (!to.ok()) {  // a worker this coordinator cannot address: not used
          if (refused_.size() < 1024 && refused_.insert(s.worker_id).second)
            spdlog::warn("ignoring worker {}: {}", std::string(s.worker_id).substr(0, 128),
                         to.status().message());
          return;
        }
        (*to)->participant = origin;
        WorkerInfo u = WorkerFromSample(s);
        if ((*to)->matched)
          ev->workers_up.push_back(std::move(u));
        else
          (*to)->held = std::move(u);
      });
  if (!st.ok()) return st;
  ReleaseMatched(ev);
  st = dds::TakeAll<dpw_idl_CurveChunk>(
      chunk_r_.get(), "curve chunks", [&](const dpw_idl_CurveChunk& c, const dds_sample_info_t& info) {
        if (!info.valid_data || id_ != c.coordinator_id) return;  // another coordinator's
        if (!FromItsWorker(chunk_r_.get(), info, c.worker_id, "curve chunk")) return;
        ev->chunks.push_back(ChunkFromSample(c));
      });
  if (!st.ok()) return st;
  return dds::TakeAll<dpw_idl_JobStatus>(
      end_r_.get(), "job status", [&](const dpw_idl_JobStatus& s, const dds_sample_info_t& info) {
        if (!info.valid_data || id_ != s.coordinator_id) return;  // another coordinator's
        if (!FromItsWorker(end_r_.get(), info, s.worker_id, "job status")) return;
        ev->ends.push_back(EndFromSample(s));
      });
}

}  // namespace dpw
