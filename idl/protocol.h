// The DDS protocol beside its IDL (docs/design.md §7): topic names, the QoS of each topic, the
// participant set-up, and an RAII handle for DDS entities. Shared by both roles' DDS
// edges; no conversion to or from the project's own types lives here.
#pragma once

#include <dds/dds.h>

#include <atomic>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/status.h"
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

// How a process joins the DDS domain. Value type.
struct Options {
  int domain = 0;               // DDS domain id
  std::string partition;        // the service instance's partition
  std::string config;           // a Cyclone XML config (inline or file://…); empty: the
                                // environment's CYCLONEDDS_URI or Cyclone's defaults
};

// Which side of the service a DDS participant is on, for discovery (docs/design.md §7).
// Hubs (coordinators, and tools or tests that watch the service) take a participant
// index, so that a well-known unicast port, and announce themselves to every index of
// every peer host. Workers take no index (ephemeral ports) and announce themselves to the
// hub indices alone: a hub learns a worker from its announcement and answers it, but no
// worker ever hears of another, so discovery, its security handshakes and the lease
// traffic grow with the workers, not with their square.
enum class Role { kHub, kWorker };

// Returns a Cyclone config that keeps all traffic on the loopback interface: unicast
// discovery to 127.0.0.1, multicast off, `role`'s participant index (kHub: one of 0 to
// `max_participants`; kWorker: none, announcing to hub indices 0 to `max_participants`),
// a 3 s participant lease (a killed process is noticed within seconds) and a writer
// history high-watermark of 64 MB (a dead, not yet expired reader does not block writers).
// Writers keep Cyclone's default linger: a stopping worker's last report (its job
// interrupted) is delivered before its participant goes.
std::string LoopbackConfig(int max_participants, Role role = Role::kHub);

// The hub participant indices of a host (coordinators, `status`, tests' observers): what
// the coordinator's own config holds and workers announce themselves to by default.
inline constexpr int kHubParticipants = 16;

// Returns a Cyclone config that binds the one network interface `iface` (a name such as
// eth0, or one of its IPv4/IPv6 addresses), with the loopback config's 3 s lease and
// writer watermark. No `peers`: multicast discovery (a LAN); a kWorker then sends its
// announcements by multicast but receives no multicast at all, so that only hubs hear
// them, and all data goes by unicast. With `peers` (addresses or host names): multicast
// off, unicast discovery to those hosts with `role`'s participant index, as in
// LoopbackConfig. InvalidArgument for an empty or malformed interface or peer, or
// `max_participants` outside [1, 1000].
StatusOr<std::string> InterfaceConfig(const std::string& iface, int max_participants,
                                      const std::vector<std::string>& peers = {},
                                      Role role = Role::kHub);

// Returns `config` (when empty: $CYCLONEDDS_URI, if set) followed by `fragment` (a
// <CycloneDDS> document, e.g. a <Security> section), comma-separated: Cyclone reads such
// a list of XML fragments and file URIs in order, later ones adding to earlier ones.
std::string ConfigWith(const std::string& config, const std::string& fragment);

// The partition name of service instance `service`.
std::string PartitionOf(const std::string& service);

// The partition in which worker `worker_id` of the service in `partition` reads its
// JobAssignments: the coordinator writes each one to its worker alone, so an assignment
// costs one message and one wake-up however many workers there are. InvalidArgument if
// `worker_id` is empty or holds a partition wildcard (* or ?) or a backslash.
StatusOr<std::string> WorkerPartitionOf(const std::string& partition, const std::string& worker_id);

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
