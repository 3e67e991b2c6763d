// Malformed DDS samples against a real coordinator process: a fake worker in the test
// process (the worker's own DDS edge) takes an assignment and answers it with chunks and
// statuses that are stale, another coordinator's, for a job not in the sweep, out of
// order, too long, or with a wrong digest. Each must be ignored or rejected (logged where
// the coordinator logs it), and none of their rows may reach the DB: a real worker then
// finishes the sweep and every curve must equal an in-process run bit for bit.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "common/curve.h"
#include "common/version.h"
#include "idl/protocol.h"
#include "tests/integration/sweep_fixture.h"
#include "worker/service/dds_edge.h"

namespace dpw::testing {
namespace {

using std::chrono::seconds;
using Clock = std::chrono::steady_clock;

constexpr int64_t kEpisodes = 50;
const char kFakeWorker[] = "fake-worker:1:abcd";

// Rows [first, first + n) of a curve no job produces.
std::vector<EpisodeStats> BadRows(int64_t first, int64_t n) {
  std::vector<EpisodeStats> rows(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    EpisodeStats& e = rows[static_cast<size_t>(i)];
    e.episode = first + i;
    e.train_return = -12345.5 - static_cast<double>(i);
    e.test_return = (i % 2) ? NAN : 777.25;
    e.steps = 7 + i;
    e.n_states = 3;
    e.n_actions = 9;
  }
  return rows;
}

// A worker in the test process: the worker's own DDS edge, driven by hand.
struct FakeWorker {
  std::unique_ptr<WorkerEdge> edge;

  // Joins the service's partition and announces `slots` slots.
  static std::unique_ptr<FakeWorker> Start(int domain, const std::string& service, int slots) {
    auto edge = WorkerEdge::Create(
        dds::Options{domain, dds::PartitionOf(service), dds::LoopbackConfig(64)}, kFakeWorker);
    EXPECT_TRUE(edge.ok()) << edge.status().message();
    if (!edge.ok()) return nullptr;
    auto w = std::make_unique<FakeWorker>();
    w->edge = std::move(edge).value();
    WorkerInfo ann;
    ann.worker_id = kFakeWorker;
    ann.host = "fake-host";
    ann.version = kDpwVersion;
    ann.pid = 1;
    ann.slots = slots;
    Status st = w->edge->PublishStatus(ann);
    EXPECT_TRUE(st.ok()) << st.message();
    return st.ok() ? std::move(w) : nullptr;
  }

  // Waits up to `timeout` for assignments, acknowledging each as a worker does; returns
  // those of the first Wait that had any (none on timeout).
  std::vector<AssignedJob> TakeAssignments(std::chrono::milliseconds timeout) {
    std::vector<AssignedJob> got;
    for (const auto deadline = Clock::now() + timeout; got.empty() && Clock::now() < deadline;) {
      std::vector<AssignedJob> jobs;
      std::vector<RejectedJob> rejected;
      std::vector<ControlMessage> controls;
      Status st = edge->Wait(0.5, &jobs, &rejected, &controls);
      EXPECT_TRUE(st.ok()) << st.message();
      if (!st.ok()) break;
      for (const auto& r : rejected) ADD_FAILURE() << "undecodable assignment: " << r.error;
      for (auto& j : jobs) {
        AttemptReport ack;
        ack.job_id = j.job_id;
        ack.attempt = j.attempt;
        st = edge->PublishEnd(j.coordinator_id, ack);
        EXPECT_TRUE(st.ok()) << st.message();
        got.push_back(std::move(j));
      }
    }
    return got;
  }
};

// Returns the number of curve rows the DB holds for job `id` (-1 when it cannot be read).
int64_t CurveRows(const std::string& db, const std::string& id) {
  sqlite3* h = nullptr;
  int64_t n = -1;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(h, "SELECT COUNT(*) FROM curve WHERE job_id = ?1", -1, &st, nullptr) ==
            SQLITE_OK &&
        sqlite3_bind_text(st, 1, id.c_str(), -1, SQLITE_TRANSIENT) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW)
      n = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
  }
  sqlite3_close(h);
  return n;
}

class BadSamplesTest : public SweepFixture {};

TEST_F(BadSamplesTest, MalformedSamplesAreLoggedAndNeverReachTheDb) {
  const std::string spec =
      WriteSpec("name = \"bad-samples\"\ntask = \"treasure_hunt\"\nseeds = 2\nepisodes = " +
                std::to_string(kEpisodes) + "\nmax_attempts = 3\n");
  auto c = Coordinator({"sweep", spec, "--local-workers", "0", "--service", service_});
  // On a failed step: the coordinator's log so far (it is stopped to collect it).
  auto log = [&] {
    c->Signal(SIGKILL);
    return "\ncoordinator stderr:\n" + c->Wait(seconds(10)).err;
  };
  auto wait_log = [&](const std::string& needle) { return c->WaitForStderr(needle, seconds(30)); };

  const std::string fake = kFakeWorker;
  const std::string bad_id(32, 'f');
  AssignedJob a;
  {
    // 1. Announce one slot and take an assignment, acknowledging it as a worker does.
    auto fw = FakeWorker::Start(domain_, service_, 1);
    ASSERT_NE(fw, nullptr);
    WorkerEdge& edge = *fw->edge;
    ASSERT_TRUE(wait_log("worker " + fake + " joined with 1 slot(s)")) << log();
    const std::vector<AssignedJob> got = fw->TakeAssignments(seconds(30));
    ASSERT_FALSE(got.empty()) << "no assignment within 30 s" << log();
    a = got.front();
    ASSERT_EQ(a.job.episodes, kEpisodes);
    ASSERT_EQ(a.job_id.size(), 32u);
    ASSERT_NE(a.job_id, bad_id);
    const std::string tag = "job " + a.job_id + " attempt " + std::to_string(a.attempt);

    // Complete curves that look valid but must be ignored without a word: for an attempt
    // that is not the current one, and for another coordinator's assignment. If either were
    // taken, the job would be done with these rows and the DB check below would fail.
    const std::vector<EpisodeStats> whole = BadRows(0, kEpisodes);
    const WorkerEdge::Final whole_final{DigestOf(whole), 0.5};
    AssignedJob stale = a;
    stale.attempt = a.attempt + 7;
    ASSERT_TRUE(edge.PublishChunk(stale, 0, whole.data(), whole.size(), &whole_final).ok());
    AssignedJob foreign = a;
    foreign.coordinator_id = "coordinator:1:00000000";
    ASSERT_TRUE(edge.PublishChunk(foreign, 0, whole.data(), whole.size(), &whole_final).ok());

    // 2a. A chunk, and a job status, for a job that is not in the sweep. (Samples of one
    // writer arrive in order: once these are logged, the ones above were taken too.)
    AssignedJob unknown = a;
    unknown.job_id = bad_id;
    ASSERT_TRUE(edge.PublishChunk(unknown, 0, whole.data(), whole.size(), &whole_final).ok());
    ASSERT_TRUE(wait_log("ignored a curve chunk from " + fake + " for job " + bad_id +
                         ", which is not in sweep bad-samples"))
        << log();
    AttemptReport no_such;
    no_such.job_id = bad_id;
    no_such.attempt = a.attempt;
    no_such.kind = AttemptKind::kFailed;
    no_such.episodes = 3;
    no_such.error = "no such job";
    ASSERT_TRUE(edge.PublishEnd(a.coordinator_id, no_such).ok());
    ASSERT_TRUE(wait_log("ignored a job status from " + fake + " for job " + bad_id)) << log();

    // 2b. Chunks of the real attempt that do not fit its curve: more rows than the job has
    // episodes; a gap at the start; a last chunk that does not start where the curve is.
    const std::vector<EpisodeStats> too_long = BadRows(0, kEpisodes + 1);
    ASSERT_TRUE(edge.PublishChunk(a, 0, too_long.data(), too_long.size()).ok());
    ASSERT_TRUE(wait_log("rejected a curve chunk of " + tag + " from " + fake + ": episodes 0..50"))
        << log();
    const std::vector<EpisodeStats> gap = BadRows(5, 10);
    ASSERT_TRUE(edge.PublishChunk(a, 5, gap.data(), gap.size()).ok());
    ASSERT_TRUE(wait_log("rejected a curve chunk of " + tag + " from " + fake + ": episodes 5..14"))
        << log();
    const std::vector<EpisodeStats> tail = BadRows(10, kEpisodes - 10);
    ASSERT_TRUE(edge.PublishChunk(a, 10, tail.data(), tail.size(), &whole_final).ok());
    ASSERT_TRUE(
        wait_log("rejected a curve chunk of " + tag + " from " + fake + ": episodes 10..49"))
        << log();

    // 2c. The right number of rows, in two chunks, but wrong values and a digest that is
    // not theirs: the attempt fails (the first failure of the job) and the job is retried.
    // None of the rejected rows above was taken, or these would be rejected too.
    const WorkerEdge::Final wrong{DigestOf(whole) ^ 1, 0.5};
    ASSERT_TRUE(edge.PublishChunk(a, 0, whole.data(), 20).ok());
    ASSERT_TRUE(edge.PublishChunk(a, 20, whole.data() + 20, whole.size() - 20, &wrong).ok());
    ASSERT_TRUE(wait_log(tag + " failed (1 of 3): curve digest mismatch")) << log();
  }  // 3. The fake worker leaves; what it held goes back to pending.
  ASSERT_TRUE(wait_log("worker " + fake + " left (")) << log();

  auto w = Worker(service_);
  auto r = c->Wait(seconds(120));
  ASSERT_FALSE(r.timed_out) << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 of 2 jobs done (2 this run)"), std::string::npos) << r.out;
  // Nothing the fake worker sent was taken as a result.
  EXPECT_EQ(r.err.find("job " + a.job_id + " done by " + fake), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("failed (2 of 3)"), std::string::npos) << r.err;
  ExpectCompleteAndIdentical(spec);
  // 4. One failure in all: the digest mismatch. Stale, foreign, unknown and rejected
  // samples cost none, and neither did jobs the fake worker held but never started.
  EXPECT_EQ(TotalFailures("bad-samples"), 1);

  // The coordinator does not stop remote workers: stop ours cleanly.
  w->Signal(SIGINT);
  const auto wr = w->Wait(seconds(30));
  EXPECT_EQ(wr.exit_code, 0) << wr.err;
}

// A job that fails for good on its last attempt's digest mismatch: the rows of that
// attempt were never verified and must not stay in the DB as the job's curve (the
// `curve` and `job_final` views do not filter by state).
TEST_F(BadSamplesTest, FailedForGoodOnADigestMismatchKeepsNoCurve) {
  const std::string spec =
      WriteSpec("name = \"bad-final\"\ntask = \"treasure_hunt\"\nseeds = 1\nepisodes = " +
                std::to_string(kEpisodes) + "\nmax_attempts = 1\n");
  auto c = Coordinator({"sweep", spec, "--local-workers", "0", "--service", service_});
  auto log = [&] {
    c->Signal(SIGKILL);
    return "\ncoordinator stderr:\n" + c->Wait(seconds(10)).err;
  };
  auto fw = FakeWorker::Start(domain_, service_, 1);
  ASSERT_NE(fw, nullptr);
  const std::vector<AssignedJob> got = fw->TakeAssignments(seconds(30));
  ASSERT_FALSE(got.empty()) << "no assignment within 30 s" << log();
  const AssignedJob& a = got.front();
  const std::vector<EpisodeStats> rows = BadRows(0, kEpisodes);
  const WorkerEdge::Final wrong{DigestOf(rows) ^ 1, 0.5};
  ASSERT_TRUE(fw->edge->PublishChunk(a, 0, rows.data(), 20).ok());
  ASSERT_TRUE(fw->edge->PublishChunk(a, 20, rows.data() + 20, rows.size() - 20, &wrong).ok());
  auto r = c->Wait(seconds(60));
  ASSERT_FALSE(r.timed_out) << r.err;
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const std::string why = " failed for good after 1 attempts: curve digest mismatch";
  EXPECT_NE(r.err.find("job " + a.job_id + why), std::string::npos) << r.err;
  EXPECT_EQ(TotalFailures("bad-final"), 1);
  EXPECT_EQ(CurveRows(db_, a.job_id), 0) << "unverified rows of a failed job are in the DB";
}

}  // namespace
}  // namespace dpw::testing
