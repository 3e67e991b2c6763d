// The store's record of failed attempts, its list of failed jobs, fresh attempts for them
// (--retry-failed) and a sweep's spec when it grows.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "coordinator/store/results_writer.h"
#include "tests/coordinator/store_test_util.h"

namespace dpw::store_test {
namespace {

// A store with sweep "s" of two jobs (lambda 0.5 seed 3, lambda 0.25 seed 4).
struct Fixture {
  TempDir dir;
  std::string path = dir.File("r.db");
  std::unique_ptr<ResultsWriter> store = OpenOrDie(path);
  NewJob a = MakeNewJob({{"lambda", 0.5}}, 3, 4);
  NewJob b = MakeNewJob({{"lambda", 0.25}}, 4, 4);

  Fixture() {
    EXPECT_TRUE(store->PutSweep(MakeSweep("s", 2)).ok());
    EXPECT_TRUE(store->AddSweepJobs("s", {a, b}).ok());
  }
  // Fails job `id`'s attempt `attempt` on worker `w`, its `failures`-th failure (default:
  // the attempt's number); `last`: for good.
  void FailAttempt(const std::string& id, int64_t attempt, const std::string& w, bool last,
                   const std::string& error, int64_t failures = -1) {
    if (failures < 0) failures = attempt;
    ASSERT_TRUE(store->JobAssigned(id, attempt, w).ok());
    const EpisodeStats rows[] = {Ep(0, 1.0), Ep(1, 2.0)};
    ASSERT_TRUE(store->AppendCurve(id, rows, 2).ok());
    Status st = last ? store->JobFailed(id, failures, error) : store->JobRetry(id, failures, error);
    ASSERT_TRUE(st.ok()) << st.message();
    ASSERT_TRUE(store->Flush().ok());
  }
};

TEST(StoreRetryTest, EveryFailedAttemptIsRecordedButNotARequeue) {
  Fixture f;
  f.FailAttempt(f.a.id, 1, "w1", false, "boom 1");
  // A requeue (an interruption: the failure count does not rise) is no failure.
  ASSERT_TRUE(f.store->JobAssigned(f.a.id, 2, "w2").ok());
  ASSERT_TRUE(f.store->JobRetry(f.a.id, 1, "interrupted").ok());
  f.FailAttempt(f.a.id, 3, "w3", true, "boom 3");
  auto h = f.store->AttemptFailures(f.a.id);
  ASSERT_TRUE(h.ok()) << h.status().message();
  ASSERT_EQ(h->size(), 2u);
  EXPECT_EQ((*h)[0].attempt, 1);
  EXPECT_EQ((*h)[0].worker, "w1");
  EXPECT_EQ((*h)[0].error, "boom 1");
  EXPECT_EQ((*h)[1].attempt, 3);
  EXPECT_EQ((*h)[1].worker, "w3");
  EXPECT_EQ((*h)[1].error, "boom 3");
  EXPECT_FALSE((*h)[1].at.empty());
  EXPECT_TRUE(f.store->AttemptFailures(f.b.id)->empty());
}

TEST(StoreRetryTest, FailedJobsListCellSeedErrorAndAttempts) {
  Fixture f;
  f.FailAttempt(f.a.id, 1, "w1", false, "boom 1");
  f.FailAttempt(f.a.id, 2, "w1", true, "boom 2");
  f.FailAttempt(f.b.id, 1, "w1", true, "bad b");
  int64_t total = 0;
  auto all = f.store->FailedJobs("s", 10, &total);
  ASSERT_TRUE(all.ok()) << all.status().message();
  EXPECT_EQ(total, 2);
  ASSERT_EQ(all->size(), 2u);
  EXPECT_EQ((*all)[0].id, f.a.id);  // membership order
  EXPECT_EQ((*all)[0].seed, 3u);
  EXPECT_EQ((*all)[0].cell, (std::map<std::string, ParamValue>{{"lambda", 0.5}}));
  EXPECT_EQ((*all)[0].attempts, 2);
  EXPECT_EQ((*all)[0].error, "boom 2");
  auto one = f.store->FailedJobs("s", 1, &total);
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(one->size(), 1u);
  EXPECT_EQ(total, 2);
}

TEST(StoreRetryTest, RetryFailedJobsGivesFreshAttemptsAndKeepsTheHistory) {
  Fixture f;
  f.FailAttempt(f.a.id, 1, "w1", false, "boom 1");
  f.FailAttempt(f.a.id, 2, "w2", true, "boom 2");
  ASSERT_TRUE(f.store->SaveCheckpoint(f.a.id, 1, 7, {1, 2, 3}).ok());
  // b is done: untouched.
  ASSERT_TRUE(f.store->JobAssigned(f.b.id, 1, "w1").ok());
  const EpisodeStats rows[] = {Ep(0, 1.0)};
  ASSERT_TRUE(f.store->AppendCurve(f.b.id, rows, 1).ok());
  ASSERT_TRUE(f.store->JobDone(f.b.id, 1, 0.5).ok());
  ASSERT_TRUE(f.store->Flush().ok());

  auto n = f.store->RetryFailedJobs("s");
  ASSERT_TRUE(n.ok()) << n.status().message();
  EXPECT_EQ(*n, 1);
  auto states = f.store->LoadSweepJobStates("s");
  ASSERT_TRUE(states.ok());
  EXPECT_EQ((*states)[0].state, JobState::kPending);
  EXPECT_EQ((*states)[0].attempts, 2);  // attempt numbers go on
  EXPECT_EQ((*states)[0].failures, 0);  // a new budget
  EXPECT_EQ((*states)[0].resume_at, 0);
  EXPECT_EQ((*states)[1].state, JobState::kDone);
  RawDb raw(f.path);
  EXPECT_EQ(
      raw.One("SELECT COUNT(*) FROM curve_rows WHERE job = (SELECT key FROM jobs WHERE id = '" +
              f.a.id + "')")
          .num,
      0);
  EXPECT_EQ(
      raw.One("SELECT COUNT(*) FROM curve_rows WHERE job = (SELECT key FROM jobs WHERE id = '" +
              f.b.id + "')")
          .num,
      1);
  EXPECT_EQ(raw.One("SELECT COUNT(*) FROM checkpoints").num, 0);
  EXPECT_EQ(f.store->AttemptFailures(f.a.id)->size(), 2u);
  // The next failure is attempt 3, counted from 1 again.
  f.FailAttempt(f.a.id, 3, "w3", false, "boom 3", /*failures=*/1);
  auto h = f.store->AttemptFailures(f.a.id);
  ASSERT_EQ(h->size(), 3u);
  EXPECT_EQ(h->back().attempt, 3);
  EXPECT_EQ(f.store->LoadSweepJobStates("s")->at(0).failures, 1);
  // Nothing failed: nothing to reset.
  EXPECT_EQ(*f.store->RetryFailedJobs("s"), 0);
  EXPECT_FALSE(f.store->RetryFailedJobs("nope").ok());
}

TEST(StoreRetryTest, AFailureWithoutHistoryIsKeptFromTheJobsRow) {
  // A job failed before its attempt was recorded (a DB migrated from schema 5): the
  // retry keeps the failure from the job's own columns.
  Fixture f;
  f.FailAttempt(f.a.id, 1, "w1", true, "old boom");
  {
    RawDb raw(f.path, /*read_only=*/false);
    raw.Exec("DELETE FROM attempt_failures");
  }
  ASSERT_EQ(*f.store->RetryFailedJobs("s"), 1);
  auto h = f.store->AttemptFailures(f.a.id);
  ASSERT_EQ(h->size(), 1u);
  EXPECT_EQ((*h)[0].attempt, 1);
  EXPECT_EQ((*h)[0].worker, "w1");
  EXPECT_EQ((*h)[0].error, "old boom");
}

TEST(StoreRetryTest, AVersionFiveDbGetsTheTableAndKeepsItsFailuresOnRetry) {
  TempDir dir;
  const std::string path = dir.File("v5.db");
  const NewJob job = MakeNewJob({{"lambda", 0.5}}, 1, 4);
  {
    auto s = OpenOrDie(path);
    ASSERT_TRUE(s->PutSweep(MakeSweep("s", 1)).ok());
    ASSERT_TRUE(s->AddSweepJobs("s", {job}).ok());
    ASSERT_TRUE(s->JobAssigned(job.id, 1, "w9").ok());
    ASSERT_TRUE(s->JobFailed(job.id, 1, "failed under v5").ok());
    ASSERT_TRUE(s->Flush().ok());
  }
  {
    // Back to schema 5, the way a build of schema 5 left it.
    RawDb raw(path, /*read_only=*/false);
    raw.Exec(
        "DROP TABLE attempt_failures; DROP TABLE sweep_counts; DROP TABLE sweep_worker_done; "
        "PRAGMA user_version = 5;");
  }
  {
    auto ro = OpenReaderOrDie(path);
    ASSERT_NE(ro, nullptr);
    auto h = ro->AttemptFailures(job.id);
    ASSERT_TRUE(h.ok()) << h.status().message();
    EXPECT_TRUE(h->empty());
    EXPECT_EQ(ro->FailedJobs("s", 10)->size(), 1u);
  }
  auto rw = OpenOrDie(path);  // migrates
  ASSERT_NE(rw, nullptr);
  EXPECT_EQ(*rw->RetryFailedJobs("s"), 1);
  auto h = rw->AttemptFailures(job.id);
  ASSERT_TRUE(h.ok());
  ASSERT_EQ(h->size(), 1u);
  EXPECT_EQ((*h)[0].worker, "w9");
  EXPECT_EQ((*h)[0].error, "failed under v5");
  RawDb raw(path);
  EXPECT_EQ(raw.One("PRAGMA user_version").num, kStoreSchemaVersion);
}

TEST(StoreRetryTest, RetryTouchesOnlyTheSweepsMembers) {
  Fixture f;
  const NewJob c = MakeNewJob({{"lambda", 0.75}}, 1, 4);
  ASSERT_TRUE(f.store->PutSweep(MakeSweep("other", 1)).ok());
  ASSERT_TRUE(f.store->AddSweepJobs("other", {c}).ok());
  f.FailAttempt(c.id, 1, "w1", true, "c failed");
  f.FailAttempt(f.a.id, 1, "w1", true, "a failed");
  EXPECT_EQ(*f.store->RetryFailedJobs("s"), 1);
  EXPECT_EQ(f.store->LoadSweepJobStates("other")->at(0).state, JobState::kFailed);
  // A job shared by both sweeps is retried by either.
  ASSERT_TRUE(f.store->AddSweepJobs("s", {c}).ok());
  EXPECT_EQ(*f.store->RetryFailedJobs("s"), 1);
  EXPECT_EQ(f.store->LoadSweepJobStates("other")->at(0).state, JobState::kPending);
}

TEST(StoreRetryTest, UpdateSweepSpecSetsTextAndCount) {
  Fixture f;
  ASSERT_TRUE(f.store->UpdateSweepSpec("s", "new text", 5).ok());
  auto rec = f.store->GetSweep("s");
  ASSERT_TRUE(rec.ok() && *rec);
  EXPECT_EQ((*rec)->spec, "new text");
  EXPECT_EQ((*rec)->n_jobs, 5);
  EXPECT_EQ(f.store->UpdateSweepSpec("nope", "x", 1).code(), Status::Code::kNotFound);
  // The same text again is no conflict.
  EXPECT_TRUE(f.store->PutSweep(MakeSweep("s", 5, "new text")).ok());
}

}  // namespace
}  // namespace dpw::store_test
