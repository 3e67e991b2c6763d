// A hostile participant against real sweeps (real processes, DDS on loopback, a real DB):
// forged curves, statuses, control messages, assignments and disposals, a worker that
// never answers and one that acknowledges and goes silent. The DB must equal an
// undisturbed run, and the sweep must end.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>

#include "idl/protocol.h"
#include "tests/integration/sweep_fixture.h"
#include "tests/support/hostile_peer.h"

namespace dpw::testing {
namespace {

using std::chrono::seconds;

std::string Spec(const std::string& name, int seeds, int episodes) {
  return "name = \"" + name + "\"\ntask = \"treasure_hunt\"\nseeds = " + std::to_string(seeds) +
         "\nepisodes = " + std::to_string(episodes) +
         "\njob_timeout = 3\n[grid]\nlambda = [0.0, 0.5]\ninit = [1, 5]\n";
}

class HostilePeerTest : public SweepFixture {};

TEST_F(HostilePeerTest, AnInsecureSweepIgnoresForgeriesAndIsNotStalled) {
  HostilePeer evil(domain_, dds::LoopbackConfig(64));
  ASSERT_TRUE(evil.ok());
  const std::string spec = WriteSpec(Spec("hostile", 40, 1500));
  auto c = Coordinator({"sweep", spec, "--local-workers", "2", "--insecure"});
  const ProcessResult r = c->Wait(seconds(240));
  const HostileCounts n = evil.counts();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("160 of 160 jobs done"), std::string::npos) << r.out;
  // The attacker saw the sweep's traffic (the sweep is insecure) and tried everything …
  EXPECT_GT(n.workers_seen, 0);
  EXPECT_GT(n.assignments_seen, 0);
  EXPECT_GT(n.forged_chunks, 0);
  EXPECT_GT(n.forged_statuses, 0);
  EXPECT_GT(n.forged_controls, 0);
  EXPECT_GT(n.forged_assignments, 0);
  EXPECT_GT(n.silent_assignments, 0);
  // … but no worker ran a stranger's job, the silent workers were set aside, and every
  // curve is the one the job gives.
  EXPECT_EQ(n.evil_chunks_seen, 0);
  EXPECT_NE(r.err.find("worker silent:1:0000aaaa set aside"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("worker mute:1:0000bbbb set aside"), std::string::npos) << r.err;
  const ProcessResult status = RunCoordinator({"status", "--sweep", "hostile"});
  EXPECT_NE(status.out.find("(2 set aside: they get no work)"), std::string::npos) << status.out;
  ExpectCompleteAndIdentical(spec);
}

TEST_F(HostilePeerTest, ASecureSweepIsOutOfTheOutsidersReach) {
  // The default: a local sweep with throw-away credentials of its own.
  HostilePeer evil(domain_, dds::LoopbackConfig(64));
  ASSERT_TRUE(evil.ok());
  const std::string spec = WriteSpec(Spec("secure", 20, 1500));
  // No CYCLONEDDS_URI: the coordinator's own loopback config, hence a local sweep.
  const ProcessResult r = RunProcess({DPW_COORDINATOR_BIN, "sweep", spec, "--db", db_, "--domain",
                                      std::to_string(domain_), "--verbose", "--local-workers", "2"},
                                     {{"CYCLONEDDS_URI", ""}}, seconds(240));
  const HostileCounts n = evil.counts();
  EXPECT_NE(r.err.find("DDS Security: throw-away CA"), std::string::npos) << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("80 of 80 jobs done"), std::string::npos) << r.out;
  // It matched no endpoint of the sweep: it saw nothing, and nothing it wrote arrived.
  EXPECT_EQ(n.matched, 0);
  EXPECT_EQ(n.workers_seen, 0);
  EXPECT_EQ(n.assignments_seen, 0);
  EXPECT_EQ(n.silent_assignments, 0);
  EXPECT_EQ(r.err.find("set aside"), std::string::npos) << r.err;  // its workers were not seen
  EXPECT_EQ(TotalFailures("secure"), 0);
  ExpectCompleteAndIdentical(spec);
}

TEST_F(HostilePeerTest, TwoSweepsSharingAServiceBothFinishWithTheirWholeResults) {
  const std::string shared = "shared-" + service_;
  const std::string a = WriteSpec(Spec("first", 10, 200), "a.toml");
  const std::string b = WriteSpec(Spec("second", 60, 1500), "b.toml");
  const std::string db_a = dir_ + "/a.db", db_b = dir_ + "/b.db";
  db_ = db_b;
  // Insecure, so that each sees the other's workers (secure, each would have a CA of its own).
  auto second =
      Coordinator({"sweep", b, "--local-workers", "1", "--service", shared, "--insecure"});
  ASSERT_TRUE(second->WaitForStderr("joined with 1 slot(s)", seconds(30)));
  db_ = db_a;
  auto first =
      Coordinator({"sweep", a, "--local-workers", "1", "--service", shared, "--insecure"});
  const ProcessResult ra = first->Wait(seconds(120));
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  // The first sweep's end (its shutdown of its own worker) must not stop the second's.
  const ProcessResult rb = second->Wait(seconds(240));
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  EXPECT_NE(rb.out.find("240 of 240 jobs done"), std::string::npos) << rb.out;
  db_ = db_a;
  ExpectCompleteAndIdentical(a);
  db_ = db_b;
  ExpectCompleteAndIdentical(b);
}

}  // namespace
}  // namespace dpw::testing
