// The generated Cyclone configs: their text, and that Cyclone accepts them (a domain is
// created on loopback only; no traffic leaves the machine).
#include "idl/protocol.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace dpw::dds {
namespace {

bool Has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// Creates (and deletes) a DDS domain with `config` and a participant in it; returns the
// DDS return code (> 0 on success).
dds_return_t TryDomain(int domain, const std::string& config) {
  const dds_entity_t dom = dds_create_domain(domain, config.c_str());
  if (dom < 0) return dom;
  const dds_entity_t p = dds_create_participant(domain, nullptr, nullptr);
  dds_delete(dom);
  return p;
}

TEST(InterfaceConfigTest, ANameWithoutPeersIsMulticastDiscoveryOnThatInterface) {
  auto c = InterfaceConfig("eth0", 64);
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_TRUE(Has(*c, "<NetworkInterface name=\"eth0\"/>")) << *c;
  EXPECT_TRUE(Has(*c, "<AllowMulticast>true</AllowMulticast>")) << *c;
  EXPECT_FALSE(Has(*c, "<Peers>")) << *c;
  EXPECT_TRUE(Has(*c, "<LeaseDuration>3 s</LeaseDuration>")) << *c;
  EXPECT_TRUE(Has(*c, "<WhcHigh>64 MB</WhcHigh>")) << *c;
}

TEST(InterfaceConfigTest, AnAddressWithPeersIsUnicastDiscoveryWithParticipantIndices) {
  auto c = InterfaceConfig("10.1.2.3", 40, {"10.1.2.3", "10.1.2.4", "worker-7.example"});
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_TRUE(Has(*c, "<NetworkInterface address=\"10.1.2.3\"/>")) << *c;
  EXPECT_TRUE(Has(*c, "<AllowMulticast>false</AllowMulticast>")) << *c;
  EXPECT_TRUE(Has(*c, "<ParticipantIndex>auto</ParticipantIndex>")) << *c;
  EXPECT_TRUE(Has(*c, "<MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>")) << *c;
  EXPECT_TRUE(Has(*c,
                  "<Peers><Peer address=\"10.1.2.3\"/><Peer address=\"10.1.2.4\"/>"
                  "<Peer address=\"worker-7.example\"/></Peers>"))
      << *c;
  auto v6 = InterfaceConfig("fe80::1%eth0", 8, {"fe80::2"});
  ASSERT_TRUE(v6.ok());
  EXPECT_TRUE(Has(*v6, "address=\"fe80::1%eth0\"")) << *v6;
}

TEST(InterfaceConfigTest, MalformedInputIsRejectedWithTheOptionNamed) {
  auto empty = InterfaceConfig("", 64);
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.status().code(), Status::Code::kInvalidArgument);
  EXPECT_TRUE(Has(empty.status().message(), "--interface")) << empty.status().message();
  auto xml = InterfaceConfig("eth0\"/><x", 64);
  ASSERT_FALSE(xml.ok());
  auto peer = InterfaceConfig("eth0", 64, {"10.0.0.1", "a b"});
  ASSERT_FALSE(peer.ok());
  EXPECT_TRUE(Has(peer.status().message(), "--peer")) << peer.status().message();
  EXPECT_FALSE(InterfaceConfig("eth0", 0).ok());
  EXPECT_FALSE(InterfaceConfig("eth0", 1001).ok());
}

TEST(InterfaceConfigTest, CycloneAcceptsTheConfigAndHonoursTheInterface) {
  // Loopback by name and by address, unicast to 127.0.0.1: nothing leaves the machine.
  auto by_name = InterfaceConfig("lo", 16, {"127.0.0.1"});
  ASSERT_TRUE(by_name.ok());
  EXPECT_GT(TryDomain(211, *by_name), 0);
  auto by_addr = InterfaceConfig("127.0.0.1", 16, {"127.0.0.1"});
  ASSERT_TRUE(by_addr.ok());
  EXPECT_GT(TryDomain(212, *by_addr), 0);
  // An interface this machine lacks: Cyclone refuses to start, so the name is used.
  auto missing = InterfaceConfig("dpwnosuch0", 16, {"127.0.0.1"});
  ASSERT_TRUE(missing.ok());
  EXPECT_LT(TryDomain(213, *missing), 0);
}

TEST(LoopbackConfigTest, KeepsTrafficOnLoopback) {
  const std::string c = LoopbackConfig(20);
  EXPECT_TRUE(Has(c, "<NetworkInterface name=\"lo\"/>"));
  EXPECT_TRUE(Has(c, "<Peer address=\"127.0.0.1\"/>"));
  EXPECT_TRUE(Has(c, "<MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>"));
  EXPECT_GT(TryDomain(214, c), 0);
}

TEST(LoopbackConfigTest, AWorkerTakesNoIndexAndAnnouncesItselfToTheHubIndices) {
  const std::string hub = LoopbackConfig(kHubParticipants);
  EXPECT_TRUE(Has(hub, "<ParticipantIndex>auto</ParticipantIndex>")) << hub;
  const std::string w = LoopbackConfig(kHubParticipants, Role::kWorker);
  EXPECT_TRUE(Has(w, "<ParticipantIndex>none</ParticipantIndex>")) << w;
  EXPECT_TRUE(Has(w, "<MaxAutoParticipantIndex>16</MaxAutoParticipantIndex>")) << w;
  EXPECT_TRUE(Has(w, "<Peer address=\"127.0.0.1\"/>")) << w;
  EXPECT_GT(TryDomain(216, w), 0);
}

TEST(InterfaceConfigTest, AWorkersConfigIsAcceptedWithPeersAndWithMulticast) {
  auto uc = InterfaceConfig("lo", 16, {"127.0.0.1"}, Role::kWorker);
  ASSERT_TRUE(uc.ok());
  EXPECT_TRUE(Has(*uc, "<ParticipantIndex>none</ParticipantIndex>")) << *uc;
  EXPECT_TRUE(Has(*uc, "<AllowMulticast>false</AllowMulticast>")) << *uc;
  EXPECT_GT(TryDomain(217, *uc), 0);
  // Multicast: announcements sent by multicast, none received, data by unicast.
  auto mc = InterfaceConfig("lo", 16, {}, Role::kWorker);
  ASSERT_TRUE(mc.ok());
  EXPECT_TRUE(Has(*mc, "<AllowMulticast>spdp</AllowMulticast>")) << *mc;
  EXPECT_TRUE(Has(*mc, "<MulticastRecvNetworkInterfaceAddresses>none")) << *mc;
  EXPECT_GT(TryDomain(218, *mc), 0);
}

TEST(ConfigWithTest, AppendsTheFragmentToTheConfigOrTheEnvironmentsAndCycloneMergesThem) {
  const char* saved = std::getenv("CYCLONEDDS_URI");
  const std::string keep = saved ? saved : "";
  const std::string frag = "<CycloneDDS><Domain Id=\"any\"><Tracing><Verbosity>warning"
                           "</Verbosity></Tracing></Domain></CycloneDDS>";
  unsetenv("CYCLONEDDS_URI");
  EXPECT_EQ(ConfigWith("", frag), frag);
  EXPECT_EQ(ConfigWith("<a/>", frag), "<a/>," + frag);
  setenv("CYCLONEDDS_URI", "file:///x.xml", 1);
  EXPECT_EQ(ConfigWith("", frag), "file:///x.xml," + frag);
  EXPECT_EQ(ConfigWith("<a/>", frag), "<a/>," + frag);  // an explicit config wins
  if (saved) setenv("CYCLONEDDS_URI", keep.c_str(), 1); else unsetenv("CYCLONEDDS_URI");
  // Cyclone takes the combined list: the loopback config, then the fragment.
  const dds_entity_t dom = dds_create_domain(215, ConfigWith(LoopbackConfig(8), frag).c_str());
  EXPECT_GT(dom, 0) << dds_strretcode(dom);
  if (dom > 0) dds_delete(dom);
}

}  // namespace
}  // namespace dpw::dds
