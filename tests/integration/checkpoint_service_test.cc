// Checkpoints of long jobs through the sweep service: a worker killed with SIGKILL, a
// coordinator interrupted with SIGINT, a worker stopped with SIGTERM; each time the job
// continues from its last stored checkpoint and the curve is bit-identical to an
// uninterrupted run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>

#include <chrono>
#include <string>
#include <thread>

#include "tests/integration/sweep_fixture.h"

namespace dpw::testing {
namespace {

using std::chrono::seconds;

// One long Treasure Hunt job (several seconds on a loaded 2-core machine).
std::string LongJobSpec(const std::string& name, int episodes = 300000) {
  return "name = \"" + name +
         "\"\ntask = \"treasure_hunt\"\nseeds = 1\nepisodes = " + std::to_string(episodes) +
         "\n[grid]\nlambda = [0.5]\ninit = [5]\n";
}

// The episode K of the first log line "… attempt N starts at episode K (checkpoint)" in
// `log`, or -1.
int64_t ResumedAt(const std::string& log, int attempt) {
  const std::string needle = "attempt " + std::to_string(attempt) + " starts at episode ";
  const size_t at = log.find(needle);
  if (at == std::string::npos) return -1;
  return std::stoll(log.substr(at + needle.size()));
}

// Waits until `sql` gives a positive integer, reading the DB every 50 ms up to `timeout`
// (a DB state has no event to wait on).
bool WaitForDb(const std::string& db_path, const std::string& sql,
               std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (QueryInt(db_path, sql) > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

class CheckpointServiceTest : public SweepFixture {};

TEST_F(CheckpointServiceTest, KillNineOfTheWorkerResumesFromItsLastPeriodicCheckpoint) {
  const std::string spec = WriteSpec(LongJobSpec("ckpt-kill"));
  auto w1 = Worker(service_);
  auto c = Coordinator(
      {"sweep", spec, "--local-workers", "0", "--service", service_, "--checkpoint-every", "0.5"});
  ASSERT_TRUE(c->WaitForStderr(" stored (", seconds(60))) << "no checkpoint was stored";
  w1->Signal(SIGKILL);
  EXPECT_EQ(w1->Wait(seconds(10)).exit_code, 128 + SIGKILL);
  auto w2 = Worker(service_);
  auto r = c->Wait(seconds(240));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const int64_t k = ResumedAt(r.err, 2);
  EXPECT_GT(k, 0) << r.err;
  EXPECT_LT(k, 300000);
  ExpectCompleteAndIdentical(spec);
  EXPECT_EQ(QueryInt(db_, "SELECT count(*) FROM checkpoints"), 0);  // done: dropped
}

TEST_F(CheckpointServiceTest, SigintToTheCoordinatorKeepsRowsAndCheckpointAndResumeContinues) {
  const std::string spec = WriteSpec(LongJobSpec("ckpt-stop"));
  {
    auto c = Coordinator({"sweep", spec, "--local-workers", "1", "--checkpoint-every", "0.5"});
    ASSERT_TRUE(c->WaitForStderr(" stored (", seconds(60))) << "no checkpoint was stored";
    c->Signal(SIGINT);
    auto r = c->Wait(seconds(60));
    ASSERT_EQ(r.exit_code, 130) << r.err;
  }
  const int64_t k = QueryInt(db_, "SELECT next_episode FROM checkpoints");
  ASSERT_GT(k, 0);
  EXPECT_EQ(QueryInt(db_, "SELECT count(*) FROM curve_rows"), k);
  EXPECT_EQ(QueryInt(db_, "SELECT max(episode) FROM curve_rows"), k - 1);
  auto status = RunCoordinator({"status", "--sweep", "ckpt-stop"});
  EXPECT_NE(status.out.find("1 job(s) hold a checkpoint"), std::string::npos) << status.out;
  auto resumed =
      RunCoordinator({"resume", "--sweep", "ckpt-stop", "--local-workers", "1"}, seconds(240));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(ResumedAt(resumed.err, 2), k) << resumed.err;
  ExpectCompleteAndIdentical(spec);
  EXPECT_EQ(TotalFailures("ckpt-stop"), 0);
}

TEST_F(CheckpointServiceTest, SigintToTheCoordinatorStoresTheFinalCheckpointOfARunningJob) {
  const std::string spec = WriteSpec(LongJobSpec("ckpt-final"));
  {
    // No periodic checkpoint in this run: what is stored is the one the worker makes when
    // the interrupted coordinator cancels the job.
    auto c = Coordinator({"sweep", spec, "--local-workers", "1", "--checkpoint-every", "1000"});
    ASSERT_TRUE(WaitForDb(db_, "SELECT count(*) FROM curve_rows", seconds(60)));
    c->Signal(SIGINT);
    auto r = c->Wait(seconds(60));
    ASSERT_EQ(r.exit_code, 130) << r.err;
    EXPECT_EQ(r.err.find(" stored ("), r.err.rfind(" stored (")) << r.err;  // exactly one
  }
  const int64_t k = QueryInt(db_, "SELECT next_episode FROM checkpoints");
  ASSERT_GT(k, 0);
  EXPECT_EQ(QueryInt(db_, "SELECT count(*) FROM curve_rows"), k);
  auto resumed =
      RunCoordinator({"resume", "--sweep", "ckpt-final", "--local-workers", "1"}, seconds(240));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(ResumedAt(resumed.err, 2), k) << resumed.err;
  ExpectCompleteAndIdentical(spec);
}

TEST_F(CheckpointServiceTest, AnUnusableCheckpointFailsOneAttemptThenTheJobRunsFromZero) {
  const std::string spec = WriteSpec(LongJobSpec("ckpt-bad", 100000));
  {
    auto c = Coordinator({"sweep", spec, "--local-workers", "1", "--checkpoint-every", "1000"});
    ASSERT_TRUE(WaitForDb(db_, "SELECT count(*) FROM curve_rows", seconds(60)));
    c->Signal(SIGINT);
    ASSERT_EQ(c->Wait(seconds(60)).exit_code, 130);
  }
  ASSERT_GT(QueryInt(db_, "SELECT next_episode FROM checkpoints"), 0);
  {
    // Damage one byte in the middle of the record (its checksum no longer matches).
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(db_.c_str(), &db), SQLITE_OK);
    char* err = nullptr;
    ASSERT_EQ(sqlite3_exec(db,
                           "UPDATE checkpoints SET record = substr(record, 1, 99) || "
                           "x'ff' || substr(record, 101)",
                           nullptr, nullptr, &err),
              SQLITE_OK)
        << (err ? err : "");
    sqlite3_close(db);
  }
  auto resumed =
      RunCoordinator({"resume", "--sweep", "ckpt-bad", "--local-workers", "1"}, seconds(240));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("unusable"), std::string::npos) << resumed.err;
  EXPECT_EQ(ResumedAt(resumed.err, 3), -1) << resumed.err;  // attempt 3 started at 0
  ExpectCompleteAndIdentical(spec);
  EXPECT_EQ(TotalFailures("ckpt-bad"), 1);
}

TEST_F(CheckpointServiceTest, SigtermToTheWorkerMovesTheJobOnFromItsFinalCheckpoint) {
  const std::string spec = WriteSpec(LongJobSpec("ckpt-term"));
  auto w1 = Worker(service_);
  // Periodic checkpoints too rare to matter: the one the next attempt starts at is the
  // final one w1 makes when it stops.
  auto c = Coordinator(
      {"sweep", spec, "--local-workers", "0", "--service", service_, "--checkpoint-every", "1000"});
  // Rows stored: the job runs on w1, the only worker so far.
  ASSERT_TRUE(WaitForDb(db_, "SELECT count(*) FROM curve_rows", seconds(60)));
  auto w2 = Worker(service_);
  ASSERT_TRUE(w2->WaitForStderr("serving", seconds(30)));
  w1->Signal(SIGTERM);
  const auto wr = w1->Wait(seconds(30));
  EXPECT_EQ(wr.exit_code, 0) << wr.err;
  auto r = c->Wait(seconds(240));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(ResumedAt(r.err, 2), 0) << r.err;
  ExpectCompleteAndIdentical(spec);
  EXPECT_EQ(TotalFailures("ckpt-term"), 0) << r.err << "\n--- w1:\n" << wr.err;
}

}  // namespace
}  // namespace dpw::testing
