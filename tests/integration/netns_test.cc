// Sweeps across "hosts": three network namespaces on a bridge of the test's own (a
// fourth namespace), a coordinator in one and a worker in each of the others, joined
// with `--interface eth0` or the DDS templates of docker/dds/ — multicast discovery, then
// unicast peers with multicast off, then one worker host's link cut mid-sweep. Every interface
// involved lives in a namespace this test creates and deletes; nothing touches the machine's real
// network. Needs root (CAP_NET_ADMIN, CAP_SYS_ADMIN) and iproute2; skipped otherwise.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "tests/integration/sweep_fixture.h"

namespace dpw::testing {
namespace {

using std::chrono::seconds;

// Namespace names start with this, then the test process's pid.
constexpr const char* kPrefix = "dpwnt";

// Returns the path of iproute2's `ip`, or "" when there is none.
std::string IpBinary() {
  for (const char* p : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"})
    if (access(p, X_OK) == 0) return p;
  return "";
}

// A spec of 16 jobs of ~0.1-0.3 s each (λ = 0: every episode runs to the step cap or
// the treasure), so that a link can be cut while jobs are still out.
std::string Spec(const std::string& name) {
  return "name = \"" + name +
         "\"\ntask = \"treasure_hunt\"\nseeds = 8\nepisodes = 8000\njob_timeout = 30.0\n"
         "[grid]\nlambda = [0.0]\ninit = [1, 5]\n";
}

class NetnsTest : public SweepFixture {
 protected:
  void SetUp() override {
    SweepFixture::SetUp();
    ip_ = IpBinary();
    if (ip_.empty()) GTEST_SKIP() << "iproute2's ip is not installed";
    if (geteuid() != 0) GTEST_SKIP() << "needs root (CAP_NET_ADMIN) for ip netns";
    RemoveStaleNamespaces();
    const std::string base = kPrefix + std::to_string(getpid());
    bridge_ns_ = base + "br";
    for (int i = 1; i <= 3; ++i) hosts_.push_back(base + "h" + std::to_string(i));
    // Probe: a namespace we cannot create means no CAP_SYS_ADMIN/CAP_NET_ADMIN here.
    const ProcessResult probe = RunProcess({ip_, "netns", "add", bridge_ns_});
    if (probe.exit_code != 0)
      GTEST_SKIP() << "ip netns add failed (no CAP_NET_ADMIN?): " << probe.err;
    created_.push_back(bridge_ns_);
    Ip({"-n", bridge_ns_, "link", "set", "lo", "up"});
    // No IGMP snooping: the bridge floods multicast, like a plain switch.
    Ip({"-n", bridge_ns_, "link", "add", "br0", "type", "bridge", "mcast_snooping", "0"});
    Ip({"-n", bridge_ns_, "link", "set", "br0", "up"});
    for (int i = 1; i <= 3; ++i) {
      const std::string& h = hosts_[i - 1];
      const std::string port = "p" + std::to_string(i);
      Ip({"netns", "add", h});
      created_.push_back(h);
      // The pair is made inside the bridge's namespace; one end moves to the host.
      Ip({"-n", bridge_ns_, "link", "add", port, "type", "veth", "peer", "name", "eth0", "netns",
          h});
      Ip({"-n", bridge_ns_, "link", "set", port, "master", "br0", "up"});
      Ip({"-n", h, "link", "set", "lo", "up"});
      Ip({"-n", h, "addr", "add", Addr(i) + "/24", "dev", "eth0"});
      Ip({"-n", h, "link", "set", "eth0", "up"});
      if (HasFatalFailure()) return;
    }
  }

  void TearDown() override {
    children_.clear();  // SIGKILL and reap every process before its namespace goes
    for (auto it = created_.rbegin(); it != created_.rend(); ++it) {
      const ProcessResult r = RunProcess({ip_, "netns", "del", *it});
      EXPECT_EQ(r.exit_code, 0) << "ip netns del " << *it << ": " << r.err;
    }
    SweepFixture::TearDown();
  }

  // Runs `ip ARGS`, failing the test (fatally for the caller's set-up) when it fails.
  void Ip(std::vector<std::string> args) {
    args.insert(args.begin(), ip_);
    const ProcessResult r = RunProcess(args, {}, seconds(20));
    std::string cmd;
    for (const auto& a : args) cmd += a + " ";
    ASSERT_EQ(r.exit_code, 0) << cmd << ": " << r.err;
  }

  // Deletes namespaces of earlier runs whose test process is gone (a SIGKILLed run).
  void RemoveStaleNamespaces() {
    const ProcessResult list = RunProcess({ip_, "netns", "list"});
    std::istringstream in(list.out);
    std::string name, rest;
    while (in >> name) {
      std::getline(in, rest);
      if (name.rfind(kPrefix, 0) != 0) continue;
      const std::string digits = name.substr(std::string(kPrefix).size());
      const int pid = std::atoi(digits.c_str());
      if (pid > 0 && kill(pid, 0) != 0 && errno == ESRCH) RunProcess({ip_, "netns", "del", name});
    }
  }

  // The address of host `i` (1-based) on the bridge.
  static std::string Addr(int i) { return "10.0.0." + std::to_string(i); }

  // Starts `bin ARGS` in host `i`'s namespace; the child is owned by the fixture.
  ChildProcess* InHost(int i, const std::string& bin, std::vector<std::string> args) {
    args.insert(args.begin(), {ip_, "netns", "exec", hosts_[i - 1], bin});
    // No inherited Cyclone config: each process gets its own through --interface.
    children_.push_back(std::make_unique<ChildProcess>(
        args, std::map<std::string, std::string>{{"CYCLONEDDS_URI", ""}}));
    return children_.back().get();
  }

  // The DDS options every process gets: eth0, and the unicast peers when `unicast`.
  std::vector<std::string> NetArgs(bool unicast) const {
    std::vector<std::string> a = {"--interface",           "eth0",      "--domain",
                                  std::to_string(domain_), "--service", service_};
    if (unicast)
      for (int i = 1; i <= 3; ++i) a.insert(a.end(), {"--peer", Addr(i)});
    return a;
  }

  // Starts the coordinator of `spec` in host 1.
  ChildProcess* StartCoordinator(const std::string& spec, bool unicast,
                                 const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {"sweep",           spec, "--db",     db_,
                                     "--local-workers", "0",  "--verbose"};
    for (const auto& a : NetArgs(unicast)) args.push_back(a);
    args.insert(args.end(), extra.begin(), extra.end());
    return InHost(1, DPW_COORDINATOR_BIN, args);
  }

  // Starts a one-slot worker named `name` in host `i`, with --interface eth0 (and the
  // peers when `unicast`), or with `--dds-config file://docker/dds/TEMPLATE` when given.
  ChildProcess* StartWorker(int i, const std::string& name, bool unicast,
                            const std::string& dds_template = "") {
    std::vector<std::string> args = {"--slots", "1", "--name", name};
    if (dds_template.empty()) {
      for (const auto& a : NetArgs(unicast)) args.push_back(a);
    } else {
      args.insert(args.end(),
                  {"--dds-config", "file://" DPW_SOURCE_DIR "/docker/dds/" + dds_template,
                   "--domain", std::to_string(domain_), "--service", service_});
    }
    return InHost(i, DPW_WORKER_BIN, args);
  }

  // Runs the spec to completion with workers in hosts 2 and 3 (host 2's configured by the
  // command line, or by `template2` when given; host 3's by `template3`); checks the DB.
  void SweepAcrossHosts(const std::string& name, bool unicast, const std::string& template2,
                        const std::string& template3) {
    const std::string spec = WriteSpec(Spec(name));
    ChildProcess* w2 = StartWorker(2, "host2", unicast, template2);
    ChildProcess* w3 = StartWorker(3, "host3", unicast, template3);
    ChildProcess* c = StartCoordinator(spec, unicast);
    const ProcessResult r = c->Wait(seconds(60));
    ASSERT_FALSE(r.timed_out) << "the sweep did not finish: " << r.err;
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("16 of 16 jobs done"), std::string::npos) << r.out;
    ExpectCompleteAndIdentical(spec);
    // Both hosts took part: discovery worked between every pair over the bridge.
    const auto workers = WorkersThatDidJobs(name);
    bool saw2 = false, saw3 = false;
    for (const auto& w : workers) {
      saw2 |= w.rfind("host2:", 0) == 0;
      saw3 |= w.rfind("host3:", 0) == 0;
    }
    EXPECT_TRUE(saw2 && saw3) << "workers that did jobs: " << workers.size();
    EXPECT_EQ(kill(w2->pid(), 0), 0) << "worker of host 2 exited";
    EXPECT_EQ(kill(w3->pid(), 0), 0) << "worker of host 3 exited";
  }

  std::string ip_, bridge_ns_;
  std::vector<std::string> hosts_, created_;
  std::vector<std::unique_ptr<ChildProcess>> children_;
};

TEST_F(NetnsTest, SweepOverABridgeWithMulticastDiscovery) {
  // Host 3 uses the LAN template as shipped (autodetermined interface: eth0 here).
  SweepAcrossHosts("netns-mc", false, "", "lan-multicast.xml");
}

TEST_F(NetnsTest, SweepOverABridgeWithUnicastPeersAndNoMulticast) {
  // No host interface can send or receive multicast: only the peer list can work.
  for (int i = 1; i <= 3; ++i) Ip({"-n", hosts_[i - 1], "link", "set", "eth0", "multicast", "off"});
  // The templates as shipped: their example peers are these hosts' addresses.
  SweepAcrossHosts("netns-uc", true, "many-per-host.xml", "unicast-peers.xml");
}

TEST_F(NetnsTest, CuttingAWorkerHostsLinkMidSweepReassignsItsJobs) {
  const std::string spec = WriteSpec(Spec("netns-cut"));
  StartWorker(2, "host2", false);
  StartWorker(3, "host3", false);
  ChildProcess* c = StartCoordinator(spec, false);
  // Once host 2 has finished a job (and holds more), its switch port goes dead.
  ASSERT_TRUE(c->WaitForStderr("done by host2:", seconds(60))) << "host 2 never finished a job";
  Ip({"-n", bridge_ns_, "link", "set", "p2", "down"});
  // Its lease (3 s) expires and what it held goes to host 3.
  ASSERT_TRUE(c->WaitForStderr(" left (", seconds(20))) << "host 2 was never noticed lost";
  const ProcessResult r = c->Wait(seconds(60));
  ASSERT_FALSE(r.timed_out) << "the sweep did not finish: " << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("worker host2:"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("left (0 job(s)"), std::string::npos) << "host 2 held no jobs: " << r.err;
  // Every curve is complete and equal, bit for bit, to an undisturbed in-process run.
  ExpectCompleteAndIdentical(spec);
  // Host 2 had one slot: at most the job it was running counts a failure (of 3 allowed).
  EXPECT_LE(TotalFailures("netns-cut"), 1);
}

TEST_F(NetnsTest, SecureSweepAcrossHostsWithCopiedBundlesShutsOutAnUnsecuredWorker) {
  // The operator's recipe (docs/security.md): one `security create` on the coordinator's
  // host, each worker's bundle copied (one directory) to its host.
  const std::string pki = dir_ + "/pki";
  const ProcessResult made =
      RunProcess({DPW_COORDINATOR_BIN, "security", "create", pki, "--service", service_, "--worker",
                  "host2", "--worker", "host3"});
  ASSERT_EQ(made.exit_code, 0) << made.err;
  std::vector<std::string> bundles;
  for (int i = 2; i <= 3; ++i) {
    const std::string to = dir_ + "/host" + std::to_string(i) + "-bundle";
    std::filesystem::copy(pki + "/worker-host" + std::to_string(i), to,
                          std::filesystem::copy_options::recursive);
    bundles.push_back(to);
  }
  const std::string spec = WriteSpec(Spec("netns-sec"));
  for (int i = 2; i <= 3; ++i) {
    std::vector<std::string> args = {"--slots", "1", "--security", bundles[i - 2]};
    for (const auto& a : NetArgs(true)) args.push_back(a);
    InHost(i, DPW_WORKER_BIN, args);
  }
  // An unsecured worker of the same service and domain on host 3 must get no job.
  std::vector<std::string> intruder = {"--slots", "1", "--name", "intruder"};
  for (const auto& a : NetArgs(true)) intruder.push_back(a);
  ChildProcess* bad = InHost(3, DPW_WORKER_BIN, intruder);
  ChildProcess* c = StartCoordinator(spec, true, {"--security", pki + "/coordinator"});
  const ProcessResult r = c->Wait(seconds(90));
  ASSERT_FALSE(r.timed_out) << "the sweep did not finish: " << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("16 of 16 jobs done"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find("intruder"), std::string::npos)
      << "the coordinator saw the intruder: " << r.err;
  ExpectCompleteAndIdentical(spec);
  bool saw2 = false, saw3 = false;
  for (const auto& w : WorkersThatDidJobs("netns-sec")) {
    EXPECT_EQ(w.rfind("intruder", 0), std::string::npos) << w;
    saw2 |= w.rfind("host2:", 0) == 0;
    saw3 |= w.rfind("host3:", 0) == 0;
  }
  EXPECT_TRUE(saw2 && saw3) << "both secure hosts should have done jobs";
  EXPECT_EQ(kill(bad->pid(), 0), 0) << "the intruder should still be waiting for work";
}

}  // namespace
}  // namespace dpw::testing
