// How a process joins the DDS domain, as strings: the options, the Cyclone XML configs
// (loopback, one interface, unicast peers) and the partition names. No DDS header: the
// commands and the sweep runner include this, the entity code (idl/protocol.h) builds on it.
#pragma once

#include <string>
#include <vector>

#include "common/status.h"

namespace dpw::dds {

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

}  // namespace dpw::dds
