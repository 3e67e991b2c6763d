// The results store's per-sweep counts (schema 7: sweep_counts, sweep_worker_done), kept by
// the writer: after every kind of change they equal a scan of the sweep's members, also
// for jobs shared by two sweeps, a sweep that grows, a rolled-back change, retried and
// deleted sweeps, and a DB migrated from schema 6.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "coordinator/spec/sweep_expansion.h"
#include "coordinator/spec/sweep_spec.h"
#include "coordinator/store/results_writer.h"
#include "coordinator/store/schema.h"
#include "coordinator/store/sqlite_handle.h"
#include "envs/task_registry.h"
#include "tests/coordinator/store_test_util.h"

namespace dpw {
namespace {

using store_test::Dump;
using store_test::Ep;
using store_test::MakeNewJob;
using store_test::MakeSweep;
using store_test::OpenOrDie;
using store_test::OpenReaderOrDie;
using store_test::RawDb;
using store_test::TempDir;

// Checks the counts of sweep `s` in the DB at `path` against a scan of its members.
void ExpectCountsMatchScan(const std::string& path, const std::string& s) {
  RawDb db(path);
  const std::string q = "'" + s + "'";
  const std::string members =
      " FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id WHERE sj.sweep = " + q;
  EXPECT_EQ(Dump(db,
                 "SELECT pending, running, done, failed, episodes FROM sweep_counts WHERE "
                 "sweep = " +
                     q),
            Dump(db,
                 "SELECT COALESCE(SUM(j.state = 'pending'), 0), COALESCE(SUM(j.state = "
                 "'running'), 0), COALESCE(SUM(j.state = 'done'), 0), COALESCE(SUM(j.state = "
                 "'failed'), 0), COALESCE(SUM((SELECT count(*) FROM curve_rows AS c WHERE c.job "
                 "= j.key)), 0)" +
                     members))
      << "sweep " << s;
  EXPECT_NEAR(db.One("SELECT cpu_seconds FROM sweep_counts WHERE sweep = " + q).num,
              db.One("SELECT COALESCE(SUM(CASE WHEN j.state = 'done' THEN j.cpu_seconds END), "
                     "0)" +
                     members)
                  .num,
              1e-9)
      << "sweep " << s;
  EXPECT_EQ(Dump(db, "SELECT worker, done FROM sweep_worker_done WHERE sweep = " + q +
                         " AND done <> 0 ORDER BY worker"),
            Dump(db, "SELECT j.worker, count(*)" + members +
                         " AND j.state = 'done' AND j.worker IS NOT NULL GROUP BY j.worker ORDER "
                         "BY j.worker"))
      << "sweep " << s;
}

class StoreCounts : public ::testing::Test {
 protected:
  // Sweeps "a" (λ 0 and 0.5) and "b" (λ 0.5 and 0.75), 3 seeds each: the λ 0.5 jobs are
  // members of both.
  void SetUp() override {
    path_ = dir_.File("r.db");
    store_ = OpenOrDie(path_);
    ASSERT_NE(store_, nullptr);
    for (const std::string s : {"a", "b"}) {
      ASSERT_TRUE(store_->PutSweep(MakeSweep(s, 6, "spec of " + s)).ok());
      std::vector<NewJob> jobs;
      for (double lambda :
           s == "a" ? std::vector<double>{0.0, 0.5} : std::vector<double>{0.5, 0.75})
        for (int seed = 0; seed < 3; ++seed)
          jobs.push_back(MakeNewJob({{"lambda", lambda}}, seed, 4));
      ASSERT_TRUE(store_->AddSweepJobs(s, jobs).ok());
      (s == "a" ? a_ : b_) = jobs;
    }
  }
  void Check() {
    ASSERT_TRUE(store_->Flush().ok());
    ExpectCountsMatchScan(path_, "a");
    ExpectCountsMatchScan(path_, "b");
  }
  // Runs job `id` to the end on `worker` as attempt `attempt`, with 4 rows.
  void RunToEnd(const std::string& id, const std::string& worker, int attempt = 1) {
    ASSERT_TRUE(store_->JobAssigned(id, attempt, worker).ok());
    std::vector<EpisodeStats> rows;
    for (int e = 0; e < 4; ++e) rows.push_back(Ep(e, e));
    ASSERT_TRUE(store_->AppendCurve(id, rows.data(), rows.size()).ok());
    ASSERT_TRUE(store_->JobDone(id, 7, 0.25 * attempt).ok());
  }
  TempDir dir_;
  std::string path_;
  std::unique_ptr<ResultsWriter> store_;
  std::vector<NewJob> a_, b_;
};

TEST_F(StoreCounts, NewSweepsCountTheirMembersOnce) {
  Check();
  auto p = store_->Progress("a");
  ASSERT_TRUE(p.ok()) << p.status().message();
  EXPECT_EQ(p->pending, 6);
  auto all = store_->ProgressOfAll();
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->at("b").pending, 6);
}

TEST_F(StoreCounts, EveryStateChangeOfSharedAndOwnJobsIsCounted) {
  const std::string shared = a_[3].id, own = a_[0].id, other = b_[5].id;
  RunToEnd(shared, "w1");  // done in both sweeps
  Check();
  ASSERT_TRUE(store_->JobAssigned(own, 1, "w2").ok());
  std::vector<EpisodeStats> rows = {Ep(0, 1), Ep(1, 2), Ep(2, 3)};
  ASSERT_TRUE(store_->AppendCurve(own, rows.data(), rows.size()).ok());
  Check();  // running, 3 rows
  ASSERT_TRUE(store_->JobRetry(own, 1, "lost", /*keep_below=*/2).ok());
  Check();  // pending, 2 rows kept
  ASSERT_TRUE(store_->JobAssigned(own, 2, "w1", 2).ok());
  ASSERT_TRUE(store_->JobFailed(own, 2, "boom").ok());
  Check();  // failed, no rows
  RunToEnd(other, "w2");
  ASSERT_TRUE(store_->JobAssigned(b_[4].id, 1, "w1").ok());
  ASSERT_TRUE(store_->JobStarted(b_[4].id).ok());
  Check();
  auto p = store_->Progress("a");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->done, 1);
  EXPECT_EQ(p->failed, 1);
  EXPECT_EQ(p->pending, 4);
  EXPECT_EQ(p->episodes_stored, 4);
  EXPECT_DOUBLE_EQ(p->cpu_seconds, 0.25);
  auto w = store_->SweepWorkers("b", 60);
  ASSERT_TRUE(w.ok()) << w.status().message();
  ASSERT_EQ(w->size(), 2u);
  EXPECT_EQ((*w)[0].id, "w1");
  EXPECT_EQ((*w)[0].done, 1);  // the shared job
  EXPECT_EQ((*w)[0].held, 1);  // b_[4]
  EXPECT_EQ((*w)[0].started, 1);
  EXPECT_EQ((*w)[1].done, 1);  // w2: `other`
  int64_t total = -1;
  auto failed = store_->FailedJobs("a", 10, &total);
  ASSERT_TRUE(failed.ok());
  EXPECT_EQ(total, 1);
  ASSERT_EQ(failed->size(), 1u);
  EXPECT_EQ((*failed)[0].id, own);
  failed = store_->FailedJobs("b", 10, &total);
  ASSERT_TRUE(failed.ok());
  EXPECT_EQ(total, 0);
  EXPECT_TRUE(failed->empty());
}

TEST_F(StoreCounts, AChangeThatFailsCountsNothing) {
  EXPECT_EQ(store_->JobAssigned("no-such-job", 1, "w").code(), Status::Code::kNotFound);
  EXPECT_EQ(store_->JobDone("no-such-job", 1, 1.0).code(), Status::Code::kNotFound);
  Check();
}

TEST_F(StoreCounts, RetryFailedAndDeleteKeepTheOtherSweepsCounts) {
  const std::string shared = a_[4].id;
  ASSERT_TRUE(store_->JobAssigned(shared, 1, "w").ok());
  std::vector<EpisodeStats> rows = {Ep(0, 1)};
  ASSERT_TRUE(store_->AppendCurve(shared, rows.data(), rows.size()).ok());
  ASSERT_TRUE(store_->JobFailed(shared, 1, "boom", /*keep_below=*/1).ok());
  RunToEnd(a_[0].id, "w");
  Check();
  auto n = store_->RetryFailedJobs("a");
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(*n, 1);
  Check();  // "b" holds the reset job too
  auto gone = store_->DeleteSweep("a", nullptr);
  ASSERT_TRUE(gone.ok()) << gone.status().message();
  ASSERT_TRUE(store_->Flush().ok());
  ExpectCountsMatchScan(path_, "b");
  RawDb db(path_);
  EXPECT_EQ(db.One("SELECT count(*) FROM sweep_counts WHERE sweep = 'a'").num, 0);
  EXPECT_EQ(db.One("SELECT count(*) FROM sweep_worker_done WHERE sweep = 'a'").num, 0);
}

TEST_F(StoreCounts, ASweepThatGrowsCountsTheStoredJobsItTakesIn) {
  RunToEnd(b_[5].id, "w");  // done in "b" only
  ASSERT_TRUE(store_->PutSweep(MakeSweep("c", 3, "spec of c")).ok());
  ASSERT_TRUE(store_->AddSweepJobs("c", std::vector<NewJob>{b_[5], b_[4]}).ok());
  ASSERT_TRUE(
      store_->AddSweepJobs("c", std::vector<NewJob>{b_[5], MakeNewJob({{"lambda", 0.9}}, 0, 4)})
          .ok());
  Check();
  ExpectCountsMatchScan(path_, "c");
  auto p = store_->Progress("c");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->done, 1);
  EXPECT_EQ(p->pending, 2);
  EXPECT_EQ(p->episodes_stored, 4);
}

TEST_F(StoreCounts, ARunCountsWhatItFinishesFromItsClaim) {
  RunToEnd(a_[0].id, "w");
  ASSERT_TRUE(store_->ClaimSweep("a").ok());
  RunToEnd(a_[1].id, "w");
  ASSERT_TRUE(store_->Flush().ok());
  auto act = store_->Activity("a", 60);
  ASSERT_TRUE(act.ok());
  EXPECT_EQ(act->done_this_run, 1);
}

// A sweep recorded in slices of its expansion (while it runs) holds the same members at
// the same positions as one recorded at once; until it is complete its jobs not recorded
// yet count as pending.
TEST(StoreRecording, SlicesEqualOneAddAndUnrecordedJobsArePending) {
  auto spec = ParseSweepSpec(
      "name = \"r\"\ntask = \"treasure_hunt\"\nseeds = 5\nepisodes = 3\n[grid]\n"
      "lambda = [0.0, 0.5]\n",
      FindTask, TaskNames());
  ASSERT_TRUE(spec.ok()) << spec.status().message();
  auto jobs = SweepExpansion::Make(*spec, FindTask);
  ASSERT_TRUE(jobs.ok()) << jobs.status().message();
  TempDir dir;
  const std::string whole = dir.File("whole.db"), ranges = dir.File("ranges.db");
  {
    auto a = OpenOrDie(whole);
    ASSERT_TRUE(a->PutSweep(MakeSweep("r", 10, "spec")).ok());
    ASSERT_TRUE(a->AddSweepJobs("r", *jobs).ok());
  }
  auto b = OpenOrDie(ranges);
  ASSERT_TRUE(b->PutSweep(MakeSweep("r", 10, "spec")).ok());
  std::vector<NewMember> added;
  ASSERT_TRUE(b->AddSweepJobsAt("r", *jobs, {1, 4, 8}, &added).ok());
  ASSERT_EQ(added.size(), 3u);
  EXPECT_EQ(added[2].index, 8u);
  EXPECT_EQ(added[2].stored.id, jobs->IdAt(8));
  EXPECT_EQ(added[2].stored.state, JobState::kPending);
  auto p = b->Progress("r");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->pending, 10);  // 3 members and 7 jobs not recorded yet
  auto all = b->ProgressOfAll();
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->at("r").pending, 10);
  ASSERT_TRUE(b->AddSweepJobsAt("r", *jobs, {}, &added).ok());
  EXPECT_TRUE(added.empty());
  ASSERT_TRUE(b->AddSweepJobsAt("r", *jobs, {0, 2, 3, 9}, &added).ok());
  ASSERT_TRUE(b->AddSweepJobsAt("r", *jobs, {5, 6, 7}, &added).ok());
  EXPECT_EQ(added.size(), 3u);
  ASSERT_TRUE(b->AddSweepJobsAt("r", *jobs, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, &added).ok());
  EXPECT_TRUE(added.empty()) << "members are added once";
  EXPECT_EQ(b->AddSweepJobsAt("r", *jobs, {4, 3}, &added).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(b->AddSweepJobsAt("r", *jobs, {10}, &added).code(), Status::Code::kInvalidArgument);
  const std::string members = "SELECT job_id, position, cell FROM sweep_jobs ORDER BY position";
  RawDb wa(whole), wb(ranges);
  EXPECT_EQ(Dump(wa, members), Dump(wb, members));
  ExpectCountsMatchScan(ranges, "r");
  // A second sweep of the same jobs takes in a done one with its state.
  const std::string id = jobs->IdAt(1);
  ASSERT_TRUE(b->JobAssigned(id, 1, "w").ok());
  ASSERT_TRUE(b->JobDone(id, 1, 0.5).ok());
  ASSERT_TRUE(b->PutSweep(MakeSweep("s", 10, "spec of s")).ok());
  ASSERT_TRUE(b->AddSweepJobsAt("s", *jobs, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, &added).ok());
  ASSERT_EQ(added.size(), 10u);
  EXPECT_EQ(added[1].stored.state, JobState::kDone);
  EXPECT_EQ(added[1].stored.attempts, 1);
  EXPECT_EQ(added[0].stored.state, JobState::kPending);
  ASSERT_TRUE(b->Flush().ok());
  ExpectCountsMatchScan(ranges, "s");
}

TEST(StoreMigrationV7, CountsAreFilledFromTheJobs) {
  TempDir dir;
  const std::string path = dir.File("v6.db");
  ASSERT_TRUE(store_test::MakeDbOfVersion(path, 6));
  {
    RawDb raw(path, /*read_only=*/false);
    ASSERT_EQ(raw.One("PRAGMA user_version").num, 6);
    raw.Exec(
        "INSERT INTO sweeps(name, task, spec, n_jobs, state, created_at, claimed_at) VALUES "
        "('old', 'treasure_hunt', 'spec', 3, 'done', '2026-01-01T00:00:00.000Z', "
        "'2026-01-01T00:00:01.000Z'), ('empty', 'treasure_hunt', 'spec', 0, 'done', "
        "'2026-01-01T00:00:00.000Z', NULL);"
        "INSERT INTO jobs(key, id, task, seed, episodes, params, state, worker, cpu_seconds, "
        "finished_at) VALUES "
        "(1, 'j1', 'treasure_hunt', 0, 2, '{}', 'done', 'w', 1.5, '2026-01-01T00:00:00.500Z'), "
        "(2, 'j2', 'treasure_hunt', 1, 2, '{}', 'done', 'v', 2.0, '2026-01-01T00:00:02.000Z'), "
        "(3, 'j3', 'treasure_hunt', 2, 2, '{}', 'running', 'w', NULL, NULL);"
        "INSERT INTO sweep_jobs(sweep, job_id, position, cell) VALUES ('old', 'j1', 0, '{}'), "
        "('old', 'j2', 1, '{}'), ('old', 'j3', 2, '{}');"
        "INSERT INTO curve_rows VALUES (1, 0, 1, NULL, 1, 1, 1), (1, 1, 1, NULL, 1, 1, 1), "
        "(2, 0, 1, NULL, 1, 1, 1), (2, 1, 1, NULL, 1, 1, 1), (3, 0, 1, NULL, 1, 1, 1);");
  }
  { ASSERT_NE(OpenOrDie(path), nullptr); }  // migrates
  ExpectCountsMatchScan(path, "old");
  auto ro = OpenReaderOrDie(path);
  ASSERT_NE(ro, nullptr);
  auto p = ro->Progress("old");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->done, 2);
  EXPECT_EQ(p->running, 1);
  EXPECT_EQ(p->episodes_stored, 5);
  EXPECT_DOUBLE_EQ(p->cpu_seconds, 3.5);
  auto a = ro->Activity("old", 60);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->done_this_run, 1);  // j2 finished after the claim
  auto e = ro->Progress("empty");
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e->pending + e->done, 0);
}

}  // namespace
}  // namespace dpw
