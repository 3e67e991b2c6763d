// Hundreds of one-slot workers (standalone dpw-worker processes) and one coordinator: all
// on one host's loopback, then spread over 8 network-namespace "hosts" on a bridge of the
// test's own (unicast peers). Each case: every worker is serving in the coordinator's
// view within a deadline, a sweep of tiny jobs then finishes with every curve equal to
// an in-process run, and a participant configured as a worker learns of the coordinator
// but of no worker: discovery grows with the workers, not with their square
// (docs/design.md §7). The netns case needs root and iproute2; skipped otherwise.
// DPW_MANY_WORKERS sets the number of workers (default 256).
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "idl/protocol.h"
#include "tests/integration/sweep_fixture.h"

namespace dpw::testing {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::seconds;

int WorkerCount() {
  const char* e = std::getenv("DPW_MANY_WORKERS");
  return e && std::atoi(e) > 0 ? std::atoi(e) : 256;
}

std::string IpBinary() {
  for (const char* p : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"})
    if (access(p, X_OK) == 0) return p;
  return "";
}

// Returns the rows of the workers table of `db` (-1 while it cannot be read).
int WorkersSeen(const std::string& db) {
  sqlite3* h = nullptr;
  int n = -1;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(h, "SELECT COUNT(*) FROM workers", -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW)
      n = sqlite3_column_int(st, 0);
    sqlite3_finalize(st);
  }
  sqlite3_close(h);
  return n;
}

// A DDS participant configured as a worker is, counting the participants it learns of.
class DiscoveryProbe {
 public:
  explicit DiscoveryProbe(int domain)
      : domain_(dds_create_domain(
            domain, dds::LoopbackConfig(dds::kHubParticipants, dds::Role::kWorker).c_str())),
        participant_(dds_create_participant(domain, nullptr, nullptr)),
        reader_(dds_create_reader(participant_.get(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr,
                                  nullptr)) {}
  bool ok() const { return domain_.get() > 0 && participant_.get() > 0 && reader_.get() > 0; }
  // Returns the participants known now (itself included).
  int Known() const {
    constexpr int kMax = 1024;
    void* samples[kMax] = {nullptr};
    dds_sample_info_t infos[kMax];
    const dds_return_t n = dds_read(reader_.get(), samples, infos, kMax, kMax);
    int alive = 0;
    for (dds_return_t i = 0; i < n; ++i)
      if (infos[i].instance_state == DDS_IST_ALIVE) ++alive;
    if (n > 0) dds_return_loan(reader_.get(), samples, n);
    return alive;
  }

 private:
  dds::Entity domain_, participant_, reader_;
};

class ManyWorkersTest : public SweepFixture {
 protected:
  void TearDown() override {
    workers_.clear();
    for (auto it = namespaces_.rbegin(); it != namespaces_.rend(); ++it)
      RunProcess({ip_, "netns", "del", *it});
    SweepFixture::TearDown();
  }

  // Builds 8 namespace hosts 10.0.0.1-8 on a bridge; false (with the reason) if it cannot.
  bool MakeHosts(std::string* why) {
    ip_ = IpBinary();
    if (ip_.empty()) return *why = "iproute2's ip is not installed", false;
    if (geteuid() != 0) return *why = "needs root (CAP_NET_ADMIN) for ip netns", false;
    const std::string base = "dpwmw" + std::to_string(getpid());
    const std::string br = base + "br";
    const ProcessResult probe = RunProcess({ip_, "netns", "add", br});
    if (probe.exit_code != 0) return *why = "ip netns add failed: " + probe.err, false;
    namespaces_.push_back(br);
    std::vector<std::vector<std::string>> cmds = {
        {"-n", br, "link", "set", "lo", "up"},
        {"-n", br, "link", "add", "br0", "type", "bridge"},
        {"-n", br, "link", "set", "br0", "up"}};
    for (int i = 1; i <= 8; ++i) {
      const std::string h = base + "h" + std::to_string(i), port = "p" + std::to_string(i);
      cmds.push_back({"netns", "add", h});
      cmds.push_back(
          {"-n", br, "link", "add", port, "type", "veth", "peer", "name", "eth0", "netns", h});
      cmds.push_back({"-n", br, "link", "set", port, "master", "br0", "up"});
      cmds.push_back({"-n", h, "link", "set", "lo", "up"});
      cmds.push_back(
          {"-n", h, "addr", "add", "10.0.0." + std::to_string(i) + "/24", "dev", "eth0"});
      cmds.push_back({"-n", h, "link", "set", "eth0", "up"});
      hosts_.push_back(h);
    }
    for (auto& c : cmds) {
      if (c[0] == "netns") namespaces_.push_back(c[2]);
      c.insert(c.begin(), ip_);
      const ProcessResult r = RunProcess(c, {}, seconds(20));
      if (r.exit_code != 0) {
        ADD_FAILURE() << c[1] << " " << c[2] << " " << c[3] << ": " << r.err;
        return *why = "set-up failed", false;
      }
    }
    return true;
  }

  // The command line of a process of host `h` (0-based; none: this host's loopback).
  std::vector<std::string> On(int h, const std::string& bin, std::vector<std::string> args,
                              bool worker) const {
    if (hosts_.empty()) {
      if (worker) args.push_back("--loopback");
    } else {
      args.insert(args.end(), {"--interface", "eth0"});
      for (int i = 1; i <= 8; ++i)
        args.insert(args.end(), {"--peer", "10.0.0." + std::to_string(i)});
      args.insert(args.begin(), {ip_, "netns", "exec", hosts_[h % hosts_.size()], bin});
      return args;
    }
    args.insert(args.begin(), bin);
    return args;
  }

  // Each process builds its own DDS config (hub or worker role), as users' do.
  static std::map<std::string, std::string> OwnConfig() { return {{"CYCLONEDDS_URI", ""}}; }

  // Starts a coordinator of `spec` on host 0 with DB `db`.
  std::unique_ptr<ChildProcess> StartCoordinator(const std::string& spec, const std::string& db) {
    return std::make_unique<ChildProcess>(
        On(0, DPW_COORDINATOR_BIN,
           {"sweep", spec, "--db", db, "--local-workers", "0", "--service", service_, "--domain",
            std::to_string(domain_), "--insecure", "--quiet"},
           false),
        OwnConfig());
  }

  // The whole case: N workers round-robin over the hosts; all serving within the
  // deadline; a tiny-jobs sweep finishes with correct curves; the probe saw no worker.
  void ManyWorkersServeAndFinish() {
    const int n = WorkerCount();
    const auto t0 = Clock::now();
    for (int i = 0; i < n; ++i)
      workers_.push_back(
          std::make_unique<ChildProcess>(On(i, DPW_WORKER_BIN,
                                            {"--slots", "1", "--quiet", "--service", service_,
                                             "--domain", std::to_string(domain_)},
                                            true),
                                         OwnConfig()));
    std::unique_ptr<DiscoveryProbe> probe;
    if (hosts_.empty()) {
      probe = std::make_unique<DiscoveryProbe>(domain_);
      ASSERT_TRUE(probe->ok());
    }
    // 1. One job that outlasts the check (episodes of 10^8 steps, no treasure in reach)
    // holds the coordinator up while the workers join.
    const std::string hold = WriteSpec(
        "name = \"hold\"\ntask = \"treasure_hunt\"\nseeds = 1\nepisodes = 1000\n"
        "job_timeout = 100000.0\n[params]\nlambda = 0.0\nmax_steps = 100000000\n"
        "treasure_x = 1000000.0\ntreasure_y = 1000000.0\n",
        "hold.toml");
    const std::string hold_db = dir_ + "/hold.db";
    auto c = StartCoordinator(hold, hold_db);
    const auto deadline = Clock::now() + seconds(180);
    int seen = -1;
    while (Clock::now() < deadline && (seen = WorkersSeen(hold_db)) < n) {
      ASSERT_EQ(kill(c->pid(), 0), 0) << "the coordinator exited: " << c->Wait(seconds(1)).err;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));  // polling the DB
    }
    const double up_s = std::chrono::duration<double>(Clock::now() - t0).count();
    ASSERT_EQ(seen, n) << "workers serving in the coordinator's view after " << up_s << " s";
    std::fprintf(stderr, "all %d workers serving %.1f s after they started\n", n, up_s);
    if (probe) {  // it learns of the coordinator as every worker does
      while (Clock::now() < deadline && probe->Known() < 2)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      ASSERT_EQ(probe->Known(), 2) << "a worker-configured participant should know itself and "
                                      "the coordinator alone";
    }
    c->Signal(SIGTERM);
    c->Wait(seconds(30));
    // 2. Tiny jobs, ten per worker, every curve checked.
    const std::string spec =
        WriteSpec("name = \"tiny\"\ntask = \"treasure_hunt\"\nseeds = " + std::to_string(10 * n) +
                  "\nepisodes = 1\n[params]\nlambda = 0.5\n");
    const auto t1 = Clock::now();
    const ProcessResult r = StartCoordinator(spec, db_)->Wait(seconds(300));
    ASSERT_FALSE(r.timed_out) << "the sweep did not finish: " << r.err;
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const double sweep_s = std::chrono::duration<double>(Clock::now() - t1).count();
    std::fprintf(stderr, "%d tiny jobs on %d workers in %.1f s\n", 10 * n, n, sweep_s);
    ExpectCompleteAndIdentical(spec);
    // 3. After both sweeps, a worker-configured participant has still learnt of no worker
    // (the coordinators are gone; with workers discovering one another it would know
    // hundreds).
    if (probe) {
      EXPECT_LE(probe->Known(), 2) << "workers discover one another";
    }
    for (const auto& w : workers_) EXPECT_EQ(kill(w->pid(), 0), 0) << "a worker exited";
  }

  std::string ip_;
  std::vector<std::string> hosts_, namespaces_;
  std::vector<std::unique_ptr<ChildProcess>> workers_;
};

TEST_F(ManyWorkersTest, OnLoopbackAllServeAndEveryJobFinishes) { ManyWorkersServeAndFinish(); }

TEST_F(ManyWorkersTest, OverEightNamespaceHostsAllServeAndEveryJobFinishes) {
  std::string why;
  if (!MakeHosts(&why)) {
    if (HasFailure()) return;
    GTEST_SKIP() << why;
  }
  ManyWorkersServeAndFinish();
}

}  // namespace
}  // namespace dpw::testing
