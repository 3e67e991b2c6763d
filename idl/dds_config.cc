#include "idl/dds_config.h"

#include <cstdlib>
#include <cstring>

namespace dpw::dds {

namespace {

// The <Discovery> section of `role` with unicast peers `peers`: a hub takes a participant
// index up to `max_participants`, a worker none (its ports are ephemeral, so no one finds
// it but by its own announcements); both announce to indices 0..max_participants of
// every peer.
std::string UnicastDiscovery(int max_participants, Role role,
                             const std::vector<std::string>& peers) {
  std::string xml = "<Discovery><LeaseDuration>3 s</LeaseDuration>";
  // A worker announces itself every second (the 3 s lease alone gives 2.4 s), so that a
  // coordinator started after it finds it within about a second.
  xml += role == Role::kHub ? "<ParticipantIndex>auto"
                            : "<SPDPInterval>1 s</SPDPInterval><ParticipantIndex>none";
  xml += "</ParticipantIndex><MaxAutoParticipantIndex>" + std::to_string(max_participants) +
         "</MaxAutoParticipantIndex><Peers>";
  for (const auto& p : peers) xml += "<Peer address=\"" + p + "\"/>";
  return xml + "</Peers></Discovery>";
}

constexpr const char* kInternal =
    "<Internal><Watermarks><WhcHigh>64 MB</WhcHigh></Watermarks></Internal>";

}  // namespace

std::string LoopbackConfig(int max_participants, Role role) {
  return "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/>"
         "</Interfaces><AllowMulticast>false</AllowMulticast></General>" +
         UnicastDiscovery(max_participants, role, {"127.0.0.1"}) + kInternal +
         "</Domain></CycloneDDS>";
}

namespace {

// True iff `s` is a non-empty run of characters interface names, addresses and host
// names use (nothing that needs escaping in XML).
bool PlainToken(const std::string& s) {
  if (s.empty() || s.size() > 255) return false;
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '-' || c == '_' || c == ':' || c == '@' || c == '%';
    if (!ok) return false;
  }
  return true;
}

// True iff `s` looks like an IPv4 or IPv6 address rather than an interface name.
bool LooksLikeAddress(const std::string& s) {
  if (s.find(':') != std::string::npos) return true;  // IPv6
  for (const char c : s)
    if (!((c >= '0' && c <= '9') || c == '.')) return false;
  return true;
}

}  // namespace

StatusOr<std::string> InterfaceConfig(const std::string& iface, int max_participants,
                                      const std::vector<std::string>& peers, Role role) {
  if (!PlainToken(iface))
    return Status::InvalidArgument(
        "--interface: '" + iface +
        "' is not an interface name or address (letters, digits, . - _ : @ %)");
  if (max_participants < 1 || max_participants > 1000)
    return Status::InvalidArgument("max participants " + std::to_string(max_participants) +
                                   " is out of range (must be in [1, 1000])");
  for (const auto& p : peers)
    if (!PlainToken(p))
      return Status::InvalidArgument("--peer: '" + p + "' is not an address or host name");
  std::string xml = "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface ";
  xml += (LooksLikeAddress(iface) ? "address=\"" : "name=\"") + iface + "\"/></Interfaces>";
  if (!peers.empty()) {
    xml += "<AllowMulticast>false</AllowMulticast></General>" +
           UnicastDiscovery(max_participants, role, peers);
  } else if (role == Role::kHub) {
    xml +=
        "<AllowMulticast>true</AllowMulticast></General>"
        "<Discovery><LeaseDuration>3 s</LeaseDuration></Discovery>";
  } else {
    // Announcements by multicast, heard by hubs alone: a worker joins no multicast group.
    xml +=
        "<AllowMulticast>spdp</AllowMulticast><MulticastRecvNetworkInterfaceAddresses>none"
        "</MulticastRecvNetworkInterfaceAddresses></General>"
        "<Discovery><SPDPInterval>1 s</SPDPInterval><ParticipantIndex>none</ParticipantIndex>"
        "<LeaseDuration>3 s</LeaseDuration></Discovery>";
  }
  return xml + kInternal + "</Domain></CycloneDDS>";
}

std::string ConfigWith(const std::string& config, const std::string& fragment) {
  std::string base = config;
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (base.empty() && uri) base = uri;
  return base.empty() ? fragment : base + "," + fragment;
}

std::string PartitionOf(const std::string& service) { return "dpwsweep." + service; }

StatusOr<std::string> WorkerPartitionOf(const std::string& partition,
                                        const std::string& worker_id) {
  if (worker_id.empty() || worker_id.find_first_of("*?\\") != std::string::npos)
    return Status::InvalidArgument("worker id '" + worker_id +
                                   "' is empty or holds a partition wildcard (* ?) or a backslash");
  return partition + "/worker/" + worker_id;
}

}  // namespace dpw::dds
