// The DDS edges over real loopback DDS, all in this process. Assignment routing: the
// coordinator reports a worker up only once the writer of its assignments has matched
// the worker's reader, and each assignment travels in its worker's own partition, so a
// reader in another worker's partition, or in the service's partition itself, never
// receives it. A stopping worker does not wait for a reader that is gone.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <future>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "common/job.h"
#include "common/job_id.h"
#include "common/version.h"
#include "coordinator/service/dds_edge.h"
#include "envs/task_registry.h"
#include "idl/protocol.h"
#include "worker/service/dds_edge.h"

namespace dpw {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kDeadline = std::chrono::seconds(20);

// A raw JobAssignment reader in `partition`: what any process subscribed there receives.
struct Spy {
  dds::Domain d;
  dds::Entity group, reader;

  // Returns the job ids of the first take that has any, waiting at most `timeout` (at
  // least one take, after a wait of up to 0.2 s for data).
  std::vector<std::string> Take(std::chrono::milliseconds timeout) {
    std::vector<std::string> ids;
    const auto end = Clock::now() + timeout;
    do {
      dds::Entity ws(dds_create_waitset(d.participant.get()));
      dds::Entity cond(dds_create_readcondition(reader.get(), DDS_ANY_STATE));
      dds_waitset_attach(ws.get(), cond.get(), 0);
      dds_waitset_wait(ws.get(), nullptr, 0, DDS_MSECS(200));
      Status st = dds::TakeAll<dpw_idl_JobAssignment>(
          reader.get(), "assignments",
          [&](const dpw_idl_JobAssignment& a, const dds_sample_info_t& info) {
            if (info.valid_data) ids.push_back(a.job_id);
          });
      EXPECT_TRUE(st.ok()) << st.message();
    } while (ids.empty() && Clock::now() < end);
    return ids;
  }
};

class AssignmentRoutingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // Every participant of this process on loopback, in a domain of this test's own.
    setenv("CYCLONEDDS_URI", dds::LoopbackConfig(64).c_str(), 1);
    opt_.domain = 201 + static_cast<int>(getpid() % 20);
    opt_.partition = dds::PartitionOf("routing-" + std::to_string(getpid()));
  }

  std::unique_ptr<WorkerEdge> StartWorker(const std::string& id) {
    auto w = WorkerEdge::Create(opt_, id);
    EXPECT_TRUE(w.ok()) << w.status().message();
    if (!w.ok()) return nullptr;
    WorkerInfo ann;
    ann.worker_id = id;
    ann.host = "test-host";
    ann.version = kDpwVersion;
    ann.pid = 1;
    ann.slots = 1;
    EXPECT_TRUE((*w)->PublishStatus(ann).ok());
    return std::move(w).value();
  }

  std::unique_ptr<Spy> StartSpy(const std::string& partition) {
    auto s = std::make_unique<Spy>();
    dds::Options o = opt_;
    o.partition = partition;
    EXPECT_TRUE(dds::CreateDomain(o, &s->d).ok());
    auto r = dds::CreateInPartition(s->d, s->d.job_assignment.get(), false, partition, &s->group);
    EXPECT_TRUE(r.ok()) << r.status().message();
    if (r.ok()) s->reader = dds::Entity(*r);
    return s;
  }

  // Takes coordinator events until workers `want` are all up; false at the deadline.
  bool WaitUp(CoordinatorEdge& c, std::set<std::string> want) {
    for (const auto end = Clock::now() + kDeadline; !want.empty() && Clock::now() < end;) {
      EdgeEvents ev;
      EXPECT_TRUE(c.Wait(0.2, &ev).ok());
      for (const auto& u : ev.workers_up) want.erase(u.worker_id);
    }
    return want.empty();
  }

  // Takes worker `w`'s assignments until one arrives; their job ids.
  static std::vector<std::string> Received(WorkerEdge& w) {
    std::vector<std::string> ids;
    for (const auto end = Clock::now() + kDeadline; ids.empty() && Clock::now() < end;) {
      std::vector<AssignedJob> jobs;
      std::vector<RejectedJob> rejected;
      std::vector<ControlMessage> controls;
      EXPECT_TRUE(w.Wait(0.2, &jobs, &rejected, &controls).ok());
      for (const auto& j : jobs) ids.push_back(j.job_id);
    }
    return ids;
  }

  static Job TinyJob(int64_t seed) {
    auto j = MakeJob(*FindTask("treasure_hunt"), {}, seed, 1);
    EXPECT_TRUE(j.ok()) << j.status().message();
    return j.ok() ? *j : Job{};
  }

  dds::Options opt_;
};

TEST_F(AssignmentRoutingTest, EachAssignmentReachesOnlyItsWorkersPartition) {
  const std::string a_id = "routing-a:1:aaaa", b_id = "routing-b:2:bbbb";
  auto coord = CoordinatorEdge::Create(opt_, "coordinator:1:test");
  ASSERT_TRUE(coord.ok()) << coord.status().message();
  auto a = StartWorker(a_id);
  auto b = StartWorker(b_id);
  ASSERT_TRUE(a && b);
  auto a_part = dds::WorkerPartitionOf(opt_.partition, a_id);
  ASSERT_TRUE(a_part.ok());
  auto spy_a = StartSpy(*a_part);               // beside worker A, in its partition
  auto spy_service = StartSpy(opt_.partition);  // where a broadcast would go
  // Up means matched: an assignment written now is delivered.
  ASSERT_TRUE(WaitUp(**coord, {a_id, b_id}));

  const Job job_a = TinyJob(1), job_b = TinyJob(2);
  const std::string for_a = JobId(job_a), for_b = JobId(job_b);
  ASSERT_TRUE((*coord)->Assign(for_b, 1, b_id, job_b).ok());
  EXPECT_EQ(Received(*b), std::vector<std::string>{for_b});
  // B's job is delivered before A's is written: had it reached A's partition, A's spy
  // would see it first.
  ASSERT_TRUE((*coord)->Assign(for_a, 1, a_id, job_a).ok());
  EXPECT_EQ(Received(*a), std::vector<std::string>{for_a});
  EXPECT_EQ(spy_a->Take(std::chrono::seconds(10)), std::vector<std::string>{for_a});
  EXPECT_TRUE(spy_service->Take(std::chrono::milliseconds(0)).empty());
}

TEST_F(AssignmentRoutingTest, AWorkerWithoutAnAssignmentReaderIsNeverUp) {
  // An announcement with no reader in the worker's partition (as from a dpw-worker of
  // the shared-partition protocol): the coordinator must never count it as up.
  auto coord = CoordinatorEdge::Create(opt_, "coordinator:1:test");
  ASSERT_TRUE(coord.ok()) << coord.status().message();
  dds::Domain d;
  ASSERT_TRUE(dds::CreateDomain(opt_, &d).ok());
  auto writer = dds::CreateWriter(d, d.worker_status.get());
  ASSERT_TRUE(writer.ok());
  dpw_idl_WorkerStatus ghost{};
  dds::CopyBounded("routing-ghost:4:dddd", ghost.worker_id, sizeof ghost.worker_id);
  dds::CopyBounded("0.0-old", ghost.version, sizeof ghost.version);
  ghost.slots = 1;
  ASSERT_TRUE(dds::Write(*writer, &ghost, false, DDS_SECS(1)).ok());
  auto real = StartWorker("routing-real:5:eeee");
  ASSERT_TRUE(real);
  // The real worker comes up; the ghost does not, through and past the 5 s after which
  // the coordinator warns about it.
  bool real_up = false;
  for (const auto end = Clock::now() + std::chrono::seconds(6); Clock::now() < end;) {
    EdgeEvents ev;
    ASSERT_TRUE((*coord)->Wait(0.2, &ev).ok());
    for (const auto& u : ev.workers_up) {
      EXPECT_NE(u.worker_id, "routing-ghost:4:dddd");
      real_up = real_up || u.worker_id == "routing-real:5:eeee";
    }
  }
  EXPECT_TRUE(real_up);
  dds_delete(*writer);
}

TEST_F(AssignmentRoutingTest, StopReleasesAPublishWaitingForItsReader) {
  // No coordinator: a report waits (up to 10 s) for a reader to match, until Stop().
  auto w = StartWorker("routing-lonely:3:cccc");
  ASSERT_TRUE(w);
  auto publish = std::async(std::launch::async, [&] {
    AttemptReport r;
    r.job_id = "job";
    r.attempt = 1;
    r.kind = AttemptKind::kInterrupted;
    r.error = "x";
    return w->PublishEnd("coordinator:1:gone", r);
  });
  EXPECT_EQ(publish.wait_for(std::chrono::milliseconds(300)), std::future_status::timeout);
  w->Stop();
  ASSERT_EQ(publish.wait_for(std::chrono::seconds(2)), std::future_status::ready);
  EXPECT_TRUE(publish.get().ok());
}

TEST(WorkerPartitionOfTest, WildcardsAndEmptyIdsAreRejected) {
  auto ok = dds::WorkerPartitionOf("dpwsweep.svc", "host:12:abcd");
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(*ok, "dpwsweep.svc/worker/host:12:abcd");
  for (const char* bad : {"", "a*:1:x", "a?:1:x", "a\\b:1:x"}) {
    auto r = dds::WorkerPartitionOf("dpwsweep.svc", bad);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.status().message().find("wildcard"), std::string::npos);
  }
}

}  // namespace
}  // namespace dpw
