#include "tests/support/hostile_peer.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <vector>

#include "common/curve.h"
#include "common/job.h"
#include "common/job_id.h"
#include "envs/task_registry.h"
#include "idl/dpw.h"

namespace dpw::testing {
namespace {

enum Counter {
  kAssignmentsSeen,
  kWorkersSeen,
  kForgedChunks,
  kForgedStatuses,
  kForgedControls,
  kForgedAssignments,
  kEvilChunksSeen,
  kSilentAssignments,
  kMatched,
};

constexpr const char* kSilentWorker = "silent:1:0000aaaa";  // announces 8 slots, never answers
constexpr const char* kMuteWorker = "mute:1:0000bbbb";      // acknowledges, then nothing
constexpr const char* kEvilCoordinator = "evil:1";

void Copy(const std::string& s, char* dst, size_t cap) {
  const size_t n = std::min(s.size(), cap - 1);
  std::memcpy(dst, s.data(), n);
  dst[n] = '\0';
}

// QoS that matches every reader (writers) or writer (readers) of the protocol.
dds_qos_t* WriterQos() {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 64);
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(1));
  return q;
}
dds_qos_t* ReaderQos() {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  return q;
}

dds_entity_t Group(dds_entity_t participant, bool publisher, std::vector<const char*> parts) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_partition(q, static_cast<uint32_t>(parts.size()), parts.data());
  const dds_entity_t g = publisher ? dds_create_publisher(participant, q, nullptr)
                                   : dds_create_subscriber(participant, q, nullptr);
  dds_delete_qos(q);
  return g;
}

}  // namespace

HostilePeer::HostilePeer(int domain, const std::string& config) {
  domain_ = dds_create_domain(static_cast<dds_domainid_t>(domain), config.c_str());
  participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (participant_ < 0) return;
  auto topic = [&](const dds_topic_descriptor_t* d, const char* name) {
    return dds_create_topic(participant_, d, name, nullptr, nullptr);
  };
  const dds_entity_t t_status = topic(&dpw_idl_WorkerStatus_desc, "dpw_WorkerStatus");
  const dds_entity_t t_assign = topic(&dpw_idl_JobAssignment_desc, "dpw_JobAssignment");
  const dds_entity_t t_chunk = topic(&dpw_idl_CurveChunk_desc, "dpw_CurveChunk");
  const dds_entity_t t_end = topic(&dpw_idl_JobStatus_desc, "dpw_JobStatus");
  const dds_entity_t t_control = topic(&dpw_idl_Control_desc, "dpw_Control");
  // Every service, and every worker's own assignment partition.
  const dds_entity_t pub = Group(participant_, true, {"dpwsweep.*"});
  const dds_entity_t pub_workers = Group(participant_, true, {"dpwsweep.*/worker/*"});
  const dds_entity_t sub = Group(participant_, false, {"dpwsweep.*"});
  const dds_entity_t sub_workers = Group(participant_, false, {"dpwsweep.*/worker/*"});
  const dds_entity_t sub_silent = Group(participant_, false, {"dpwsweep.*/worker/silent:*"});
  const dds_entity_t sub_mute = Group(participant_, false, {"dpwsweep.*/worker/mute:*"});
  dds_qos_t* wq = WriterQos();
  dds_qos_t* rq = ReaderQos();
  chunk_w_ = dds_create_writer(pub, t_chunk, wq, nullptr);
  end_w_ = dds_create_writer(pub, t_end, wq, nullptr);
  control_w_ = dds_create_writer(pub, t_control, wq, nullptr);
  status_w_ = dds_create_writer(pub, t_status, wq, nullptr);
  silent_status_w_ = dds_create_writer(pub, t_status, wq, nullptr);
  assign_w_ = dds_create_writer(pub_workers, t_assign, wq, nullptr);
  assign_r_ = dds_create_reader(sub_workers, t_assign, rq, nullptr);
  status_r_ = dds_create_reader(sub, t_status, rq, nullptr);
  chunk_r_ = dds_create_reader(sub, t_chunk, rq, nullptr);
  silent_r_ = dds_create_reader(sub_silent, t_assign, rq, nullptr);
  mute_r_ = dds_create_reader(sub_mute, t_assign, rq, nullptr);
  dds_delete_qos(wq);
  dds_delete_qos(rq);
  for (dds_entity_t e : {chunk_w_, end_w_, control_w_, status_w_, silent_status_w_, assign_w_,
                         assign_r_, status_r_, chunk_r_, silent_r_, mute_r_})
    if (e < 0) return;
  ok_ = true;
  thread_ = std::thread([this] { Run(); });
}

HostilePeer::~HostilePeer() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (participant_ > 0) dds_delete(participant_);
  if (domain_ > 0) dds_delete(domain_);
}

HostileCounts HostilePeer::counts() const {
  HostileCounts c;
  c.assignments_seen = c_[kAssignmentsSeen];
  c.workers_seen = c_[kWorkersSeen];
  c.forged_chunks = c_[kForgedChunks];
  c.forged_statuses = c_[kForgedStatuses];
  c.forged_controls = c_[kForgedControls];
  c.forged_assignments = c_[kForgedAssignments];
  c.evil_chunks_seen = c_[kEvilChunksSeen];
  c.silent_assignments = c_[kSilentAssignments];
  c.matched = c_[kMatched];
  return c;
}

bool HostilePeer::WaitForAttacks(std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (c_[kForgedChunks] > 0 && c_[kForgedAssignments] > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // polling counters, not sync
  }
  return false;
}

void HostilePeer::OnWorker(const void* sample) {
  const auto& s = *static_cast<const dpw_idl_WorkerStatus*>(sample);
  const std::string id = s.worker_id;
  if (id == kSilentWorker || id == kMuteWorker || !workers_.insert(id).second) return;
  ++c_[kWorkersSeen];
  // Claim its identity and dispose it: the coordinator must not take it for lost.
  dpw_idl_WorkerStatus fake = s;
  fake.slots = 64;
  dds_write(status_w_, &fake);
  dds_dispose(status_w_, &fake);
  // Stop it, as every worker and as itself.
  for (const std::string& to : {std::string(), id}) {
    dpw_idl_Control c{};
    c.command = dpw_idl_CONTROL_SHUTDOWN;
    Copy(to, c.worker_id, sizeof c.worker_id);
    if (dds_write(control_w_, &c) >= 0) ++c_[kForgedControls];
  }
  // A huge job with the right id, from a coordinator of its own.
  std::map<std::string, ParamValue> given;
  auto job = MakeJob(*FindTask("treasure_hunt"), given, 1, kMaxEpisodes);
  if (!job.ok()) return;
  std::vector<dpw_idl_Param> params;
  for (const auto& [name, v] : job->params.values()) {
    dpw_idl_Param p{};
    Copy(name, p.name, sizeof p.name);
    if (const auto* i = std::get_if<int64_t>(&v)) {
      p.kind = dpw_idl_PARAM_INT;
      p.int_value = *i;
    } else if (const auto* d = std::get_if<double>(&v)) {
      p.kind = dpw_idl_PARAM_REAL;
      p.real_value = *d;
    } else {
      p.kind = dpw_idl_PARAM_STRING;
      Copy(std::get<std::string>(v), p.string_value, sizeof p.string_value);
    }
    params.push_back(p);
  }
  dpw_idl_JobAssignment a{};
  Copy(JobId(*job), a.job_id, sizeof a.job_id);
  Copy(id, a.worker_id, sizeof a.worker_id);
  Copy(kEvilCoordinator, a.coordinator_id, sizeof a.coordinator_id);
  Copy("treasure_hunt", a.task, sizeof a.task);
  a.attempt = 1;
  a.params._length = a.params._maximum = static_cast<uint32_t>(params.size());
  a.params._buffer = params.data();
  a.seed = 1;
  a.episodes = kMaxEpisodes;
  if (dds_write(assign_w_, &a) >= 0) ++c_[kForgedAssignments];
}

void HostilePeer::OnAssignment(const void* sample) {
  const auto& a = *static_cast<const dpw_idl_JobAssignment*>(sample);
  ++c_[kAssignmentsSeen];
  if (std::strcmp(a.worker_id, kSilentWorker) == 0 || std::strcmp(a.worker_id, kMuteWorker) == 0 ||
      std::strcmp(a.coordinator_id, kEvilCoordinator) == 0)
    return;
  // A whole forged curve for it, with the right attempt, coordinator, worker and digest.
  const int64_t n = std::min<int64_t>(a.episodes, 10000);
  std::vector<EpisodeStats> rows(static_cast<size_t>(n));
  std::vector<dpw_idl_EpisodeRow> wire(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    rows[i].episode = i;
    rows[i].train_return = wire[i].train_return = 1e6 + static_cast<double>(i);
    rows[i].test_return = wire[i].test_return = 0.0;
    rows[i].steps = wire[i].steps = 1;
    rows[i].n_states = wire[i].n_states = 1;
    rows[i].n_actions = wire[i].n_actions = 1;
  }
  dpw_idl_CurveChunk c{};
  Copy(a.job_id, c.job_id, sizeof c.job_id);
  Copy(a.worker_id, c.worker_id, sizeof c.worker_id);
  Copy(a.coordinator_id, c.coordinator_id, sizeof c.coordinator_id);
  c.attempt = a.attempt;
  c.first_episode = 0;
  c.rows._length = c.rows._maximum = static_cast<uint32_t>(n);
  c.rows._buffer = wire.data();
  c.last = n == a.episodes;
  c.curve_digest = DigestOf(rows);
  c.cpu_seconds = 0.001;
  if (dds_writedispose(chunk_w_, &c) >= 0) ++c_[kForgedChunks];
  // … and its failure, and its interruption, and a cancel of it.
  for (auto state : {dpw_idl_JOB_FAILED, dpw_idl_JOB_INTERRUPTED}) {
    dpw_idl_JobStatus s{};
    Copy(a.job_id, s.job_id, sizeof s.job_id);
    Copy(a.worker_id, s.worker_id, sizeof s.worker_id);
    Copy(a.coordinator_id, s.coordinator_id, sizeof s.coordinator_id);
    Copy("forged", s.error, sizeof s.error);
    s.attempt = a.attempt;
    s.state = state;
    if (dds_writedispose(end_w_, &s) >= 0) ++c_[kForgedStatuses];
  }
  dpw_idl_Control cancel{};
  cancel.command = dpw_idl_CONTROL_CANCEL_JOB;
  Copy(a.worker_id, cancel.worker_id, sizeof cancel.worker_id);
  Copy(a.job_id, cancel.job_id, sizeof cancel.job_id);
  if (dds_write(control_w_, &cancel) >= 0) ++c_[kForgedControls];
}

void HostilePeer::Silent() {
  // The silent worker: 8 slots, never a word about its jobs.
  dpw_idl_WorkerStatus s{};
  Copy(kSilentWorker, s.worker_id, sizeof s.worker_id);
  Copy("nowhere", s.host, sizeof s.host);
  Copy("0.1.0", s.version, sizeof s.version);
  s.pid = 1;
  s.slots = 8;
  dds_write(silent_status_w_, &s);
  // The mute worker: 2 slots, acknowledges what it gets, then nothing.
  Copy(kMuteWorker, s.worker_id, sizeof s.worker_id);
  s.slots = 2;
  dds_write(silent_status_w_, &s);
}

void HostilePeer::Run() {
  void* samples[64];
  dds_sample_info_t infos[64];
  auto take = [&](dds_entity_t r, auto&& fn) {
    for (;;) {
      samples[0] = nullptr;
      const dds_return_t n = dds_take(r, samples, infos, 64, 64);
      if (n <= 0) return;
      for (int i = 0; i < n; ++i)
        if (infos[i].valid_data) fn(samples[i]);
      dds_return_loan(r, samples, n);
      if (n < 64) return;
    }
  };
  dds_guid_t self;
  dds_get_guid(participant_, &self);
  auto foreign_matches = [&]() {
    int64_t n = 0;
    dds_instance_handle_t hs[256];
    for (dds_entity_t r : {assign_r_, status_r_, chunk_r_, silent_r_, mute_r_}) {
      const dds_return_t k = dds_get_matched_publications(r, hs, 256);
      for (dds_return_t i = 0; i < k && i < 256; ++i) {
        dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(r, hs[i]);
        if (ep == nullptr) continue;
        n += std::memcmp(&ep->participant_key, &self, sizeof self) != 0;
        dds_builtintopic_free_endpoint(ep);
      }
    }
    for (dds_entity_t w : {chunk_w_, end_w_, control_w_, status_w_, silent_status_w_, assign_w_}) {
      const dds_return_t k = dds_get_matched_subscriptions(w, hs, 256);
      for (dds_return_t i = 0; i < k && i < 256; ++i) {
        dds_builtintopic_endpoint_t* ep = dds_get_matched_subscription_data(w, hs[i]);
        if (ep == nullptr) continue;
        n += std::memcmp(&ep->participant_key, &self, sizeof self) != 0;
        dds_builtintopic_free_endpoint(ep);
      }
    }
    return n;
  };
  int tick = 0;
  while (!stop_.load()) {
    if (tick++ % 25 == 0) Silent();  // every ~0.5 s: keep announcing
    take(status_r_, [&](const void* s) { OnWorker(s); });
    take(assign_r_, [&](const void* a) { OnAssignment(a); });
    take(silent_r_, [&](const void*) { ++c_[kSilentAssignments]; });
    take(mute_r_, [&](const void* p) {
      const auto& a = *static_cast<const dpw_idl_JobAssignment*>(p);
      dpw_idl_JobStatus s{};
      Copy(a.job_id, s.job_id, sizeof s.job_id);
      Copy(kMuteWorker, s.worker_id, sizeof s.worker_id);
      Copy(a.coordinator_id, s.coordinator_id, sizeof s.coordinator_id);
      s.attempt = a.attempt;
      s.state = dpw_idl_JOB_RUNNING;
      dds_writedispose(end_w_, &s);
      ++c_[kSilentAssignments];
    });
    take(chunk_r_, [&](const void* p) {
      if (std::strcmp(static_cast<const dpw_idl_CurveChunk*>(p)->coordinator_id, kEvilCoordinator) == 0)
        ++c_[kEvilChunksSeen];
    });
    const int64_t m = foreign_matches();
    if (m > c_[kMatched]) c_[kMatched] = m;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the attacker's own pace
  }
}

}  // namespace dpw::testing
