#include "idl/protocol.h"

#include <cstdlib>
#include <cstring>

namespace dpw::dds {

Status DdsError(const std::string& what, dds_return_t rc) {
  return Status::IoError(what + ": " + dds_strretcode(rc));
}

namespace {

StatusOr<dds_entity_t> Check(const std::string& what, dds_entity_t e) {
  if (e < 0) return DdsError(what, e);
  return e;
}

// The QoS of each topic (docs/design.md §7). Readers and writers use the same.
void SetTopicQos(dds_entity_t topic, const Domain& d, dds_qos_t* q) {
  // Reliable everywhere; a full keep-all writer blocks up to 1 s before a timeout.
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  if (topic == d.worker_status.get()) {
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, kWorkerLease);
  } else {
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  }
  if (topic != d.control.get() && topic != d.worker_status.get()) {
    // One-shot instances: writers write-dispose them, readers purge them on take.
    dds_qset_writer_data_lifecycle(q, true);
    dds_qset_reader_data_lifecycle(q, DDS_INFINITY, 0);
  }
}

}  // namespace

Status CreateDomain(const Options& options, Domain* d) {
  if (!options.config.empty()) {
    const dds_entity_t dom = dds_create_domain(options.domain, options.config.c_str());
    if (dom < 0) return DdsError("creating DDS domain " + std::to_string(options.domain), dom);
    d->domain = Entity(dom);
  }
  auto p = Check("creating DDS participant", dds_create_participant(options.domain, nullptr, nullptr));
  if (!p.ok()) return p.status();
  d->participant = Entity(*p);
  // Writes are queued until dds_write_flush: each role flushes after a burst of writes,
  // so a one-shot instance's data, dispose and unregister (and a loop's many
  // assignments) leave in few packets.
  dds_write_set_batch(true);
  struct T {
    Entity* slot;
    const dds_topic_descriptor_t* desc;
    const char* name;
  };
  for (const T& t : {T{&d->worker_status, &dpw_idl_WorkerStatus_desc, "dpw_WorkerStatus"},
                     T{&d->job_assignment, &dpw_idl_JobAssignment_desc, "dpw_JobAssignment"},
                     T{&d->curve_chunk, &dpw_idl_CurveChunk_desc, "dpw_CurveChunk"},
                     T{&d->job_status, &dpw_idl_JobStatus_desc, "dpw_JobStatus"},
                     T{&d->control, &dpw_idl_Control_desc, "dpw_Control"}}) {
    auto topic = Check(std::string("creating topic ") + t.name,
                       dds_create_topic(d->participant.get(), t.desc, t.name, nullptr, nullptr));
    if (!topic.ok()) return topic.status();
    *t.slot = Entity(*topic);
  }
  Qos q;
  const char* part = options.partition.c_str();
  dds_qset_partition(q.get(), 1, &part);
  auto pub = Check("creating publisher", dds_create_publisher(d->participant.get(), q.get(), nullptr));
  if (!pub.ok()) return pub.status();
  d->publisher = Entity(*pub);
  auto sub = Check("creating subscriber", dds_create_subscriber(d->participant.get(), q.get(), nullptr));
  if (!sub.ok()) return sub.status();
  d->subscriber = Entity(*sub);
  return Status::Ok();
}

StatusOr<dds_entity_t> CreateWriter(const Domain& d, dds_entity_t topic) {
  Qos q;
  SetTopicQos(topic, d, q.get());
  return Check("creating writer", dds_create_writer(d.publisher.get(), topic, q.get(), nullptr));
}

StatusOr<dds_entity_t> CreateReader(const Domain& d, dds_entity_t topic) {
  Qos q;
  SetTopicQos(topic, d, q.get());
  return Check("creating reader", dds_create_reader(d.subscriber.get(), topic, q.get(), nullptr));
}

StatusOr<dds_entity_t> CreateInPartition(const Domain& d, dds_entity_t topic, bool writer,
                                         const std::string& partition, Entity* group) {
  Qos gq;
  const char* part = partition.c_str();
  dds_qset_partition(gq.get(), 1, &part);
  auto g = Check(writer ? "creating publisher" : "creating subscriber",
                 writer ? dds_create_publisher(d.participant.get(), gq.get(), nullptr)
                        : dds_create_subscriber(d.participant.get(), gq.get(), nullptr));
  if (!g.ok()) return g.status();
  *group = Entity(*g);
  Qos q;
  SetTopicQos(topic, d, q.get());
  return Check(writer ? "creating writer" : "creating reader",
               writer ? dds_create_writer(group->get(), topic, q.get(), nullptr)
                      : dds_create_reader(group->get(), topic, q.get(), nullptr));
}

Status Write(dds_entity_t writer, const void* sample, bool one_shot, dds_duration_t patience,
             const std::atomic<bool>* stop, bool flush) {
  const dds_time_t give_up = dds_time() + patience;
  auto retry = [&](auto&& op, const char* what) -> Status {
    for (;;) {
      const dds_return_t rc = op();
      if (rc >= 0 || rc == DDS_RETCODE_PRECONDITION_NOT_MET) return Status::Ok();
      if (rc != DDS_RETCODE_TIMEOUT || (stop && stop->load()) || dds_time() > give_up)
        return DdsError(what, rc);
    }
  };
  Status st = retry([&] { return one_shot ? dds_writedispose(writer, sample) : dds_write(writer, sample); },
                    "publishing");
  if (st.ok() && one_shot)
    st = retry([&] { return dds_unregister_instance(writer, sample); }, "unregistering");
  if (flush) dds_write_flush(writer);  // batching is on (CreateDomain); returns nothing
  return st;
}

std::string GuidHex(const dds_guid_t& g) {
  static const char kDigits[] = "0123456789abcdef";
  std::string out(2 * sizeof g.v, '0');
  for (size_t i = 0; i < sizeof g.v; ++i) {
    out[2 * i] = kDigits[g.v[i] >> 4];
    out[2 * i + 1] = kDigits[g.v[i] & 15];
  }
  return out;
}

StatusOr<std::string> ParticipantGuidOf(dds_entity_t entity) {
  const dds_entity_t p = dds_get_participant(entity);
  if (p < 0) return DdsError("finding the participant", p);
  dds_guid_t g;
  const dds_return_t rc = dds_get_guid(p, &g);
  if (rc < 0) return DdsError("reading the participant's GUID", rc);
  return GuidHex(g);
}

void WriterOrigins::Learn(dds_entity_t reader) {
  dds_subscription_matched_status_t st;
  if (dds_get_subscription_matched_status(reader, &st) != DDS_RETCODE_OK) return;
  uint32_t& seen = matched_[reader];
  if (st.total_count == seen) return;
  seen = st.total_count;
  std::vector<dds_instance_handle_t> hs(st.current_count + 16);
  const dds_return_t n = dds_get_matched_publications(reader, hs.data(), hs.size());
  for (dds_return_t i = 0; i < n && static_cast<size_t>(i) < hs.size(); ++i) Of(reader, hs[i]);
}

std::string WriterOrigins::Of(dds_entity_t reader, dds_instance_handle_t publication) {
  if (publication == 0) return "";
  if (auto it = cache_.find(publication); it != cache_.end()) return it->second;
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication);
  if (ep == nullptr) return "";
  std::string guid = GuidHex(ep->participant_key);
  dds_builtintopic_free_endpoint(ep);
  cache_.emplace(publication, guid);
  return guid;
}

bool CopyBounded(const std::string& s, char* dst, size_t cap) {
  if (s.size() + 1 > cap) return false;
  std::memcpy(dst, s.c_str(), s.size() + 1);
  return true;
}

}  // namespace dpw::dds
