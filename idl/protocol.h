// The DDS protocol beside its IDL (docs/design.md §7): topic names, the QoS of each topic, the
// participant set-up, and an RAII handle for DDS entities (the configuration strings are in
// idl/dds_config.h). Shared by both roles' DDS
// edges; no conversion to or from the project's own types lives here.
#pragma once

#include <dds/dds.h>

#include <atomic>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/status.h"
#include "idl/dds_config.h"
#include "idl/dpw.h"
#include "idl/timings.h"

namespace dpw::dds {

// Owns one DDS entity (participant, topic, reader, writer, waitset, condition) and
// deletes it (with its children) on destruction. Move-only.
class Entity {
 public:
  Entity() = default;
  // Takes ownership of `e` (a negative value is an error code and owns nothing).
  explicit Entity(dds_entity_t e) : e_(e) {}
  ~Entity() { Reset(); }
  Entity(Entity&& o) noexcept : e_(o.e_) { o.e_ = 0; }
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      Reset();
      e_ = o.e_;
      o.e_ = 0;
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  // Returns the handle (0 when empty).
  dds_entity_t get() const { return e_; }
  // Deletes the entity now, if any.
  void Reset() {
    if (e_ > 0) dds_delete(e_);
    e_ = 0;
  }

 private:
  dds_entity_t e_ = 0;
};

// Owns a dds_qos_t. Move-only.
class Qos {
 public:
  Qos() : q_(dds_create_qos()) {}
  ~Qos() { dds_delete_qos(q_); }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  // Returns the QoS for DDS calls.
  dds_qos_t* get() const { return q_; }

 private:
  dds_qos_t* q_;
};

// Returns `what` with the text of DDS return code `rc` as an error status.
Status DdsError(const std::string& what, dds_return_t rc);

// One process's participant and the five topics of the protocol.
struct Domain {
  Entity domain;       // only when a config was given (dds_create_domain)
  Entity participant;
  Entity worker_status, job_assignment, curve_chunk, job_status, control;  // topics
  Entity publisher, subscriber;  // in the service's partition
};

// Creates the participant, topics, publisher and subscriber of `options` in `out`, and
// turns on write batching: every write must be followed, after its burst, by
// dds_write_flush on its writer.
Status CreateDomain(const Options& options, Domain* out);

// Liveliness lease of WorkerStatus writers: a silent worker is lost after this.
inline constexpr dds_duration_t kWorkerLease =
    static_cast<dds_duration_t>(protocol::kWorkerLeaseS * 1e9);

// Creates the writer of `topic` with the protocol's QoS for it.
StatusOr<dds_entity_t> CreateWriter(const Domain& d, dds_entity_t topic);
// Creates the reader of `topic` with the protocol's QoS for it.
StatusOr<dds_entity_t> CreateReader(const Domain& d, dds_entity_t topic);
// Creates, in `*group`, a publisher (`writer` true) or subscriber in `partition` alone,
// and in it the writer or reader of `topic` with the protocol's QoS, returned. Resetting
// `*group` deletes both.
StatusOr<dds_entity_t> CreateInPartition(const Domain& d, dds_entity_t topic, bool writer,
                                         const std::string& partition, Entity* group);

// Writes `sample` with `writer` (and, when `one_shot`, disposes and unregisters its
// instance), then flushes the writer unless `flush` is false (the caller flushes later).
// A reliable keep-all writer whose reader does not acknowledge (full, or dead and not yet
// expired) returns TIMEOUT after max_blocking_time: the write is retried until `patience`
// has passed or `*stop` (when given) becomes true.
Status Write(dds_entity_t writer, const void* sample, bool one_shot, dds_duration_t patience,
             const std::atomic<bool>* stop = nullptr, bool flush = true);

// Takes every sample `reader` holds (loaned, in batches) and calls fn(sample, info) for
// each, T being the reader's sample type. Returns the first DDS error, naming `what`.
template <class T, class Fn>
Status TakeAll(dds_entity_t reader, const char* what, Fn&& fn) {
  constexpr int kBatch = 256;
  void* samples[kBatch];
  dds_sample_info_t infos[kBatch];
  for (;;) {
    samples[0] = nullptr;
    const dds_return_t got = dds_take(reader, samples, infos, kBatch, kBatch);
    if (got < 0) return DdsError(std::string("taking ") + what, got);
    for (int i = 0; i < got; ++i) fn(*static_cast<const T*>(samples[i]), infos[i]);
    if (got > 0) dds_return_loan(reader, samples, got);
    if (got < kBatch) return Status::Ok();
  }
}

// Returns the GUID `g` as 32 lowercase hex digits.
std::string GuidHex(const dds_guid_t& g);
// Returns the GUID (hex) of the participant that owns `entity` (itself a participant, or
// one of its readers or writers).
StatusOr<std::string> ParticipantGuidOf(dds_entity_t entity);

// Tells which participant wrote a sample: the sample info's publication handle resolved
// through the reader's matched-publication data (what DDS itself knows of the writer;
// nothing inside the sample counts), cached per handle. Not thread-safe.
class WriterOrigins {
 public:
  // Returns the GUID (hex) of the participant owning the writer `publication` that
  // `reader` matched, or "" when DDS no longer knows that writer.
  std::string Of(dds_entity_t reader, dds_instance_handle_t publication);
  // Resolves the writers `reader` matches now, if any matched since the last call: a
  // writer's samples outlive DDS's knowledge of it (a worker's last report, taken after
  // it left), so call this before each take. Cheap when nothing matched.
  void Learn(dds_entity_t reader);

 private:
  std::unordered_map<dds_instance_handle_t, std::string> cache_;
  std::unordered_map<dds_entity_t, uint32_t> matched_;  // per reader: total matches seen
};

// Returns the value of IDL enum field `e` as sent: a hostile sample may hold a value
// outside the enum, which must not be loaded as the enum type.
template <typename E>
uint32_t RawEnum(const E& e) {
  static_assert(sizeof(E) == sizeof(uint32_t), "IDL enums are 32-bit");
  uint32_t v;
  std::memcpy(&v, &e, sizeof v);
  return v;
}

// Copies `s` into the bounded IDL string `dst` of capacity `cap` (including the NUL);
// returns false if it does not fit.
bool CopyBounded(const std::string& s, char* dst, size_t cap);

}  // namespace dpw::dds
