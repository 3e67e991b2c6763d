// The store's checkpoints (schema 3): the migration from schema 2, SaveCheckpoint /
// DropCheckpoint / LoadCheckpoint, and retries that keep the rows below a resume point.
#include <gtest/gtest.h>

#include <cmath>

#include "coordinator/store/results_writer.h"
#include "coordinator/store/schema.h"
#include "coordinator/store/sqlite_handle.h"
#include "tests/coordinator/store_test_util.h"

namespace dpw {
namespace {

using store_test::Ep;
using store_test::MakeNewJob;
using store_test::MakeSweep;
using store_test::OpenOrDie;
using store_test::OpenReaderOrDie;
using store_test::RawDb;
using store_test::TempDir;

std::vector<EpisodeStats> Curve(int first, int n) {
  std::vector<EpisodeStats> c;
  for (int e = first; e < first + n; ++e) c.push_back(Ep(e, 1.0 + e));
  return c;
}

int64_t RowsOf(RawDb& db, const std::string& id) {
  return static_cast<int64_t>(db.One("SELECT count(*) FROM curve WHERE job_id = '" + id + "'").num);
}

TEST(StoreMigrationV3, VersionTwoDbGetsTheCheckpointsTableKeepingItsRows) {
  TempDir dir;
  const std::string path = dir.File("v2.db");
  {
    auto db = store::Db::Open(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    ASSERT_TRUE(db.ok()) << db.status().message();
    ASSERT_TRUE(db->Exec("PRAGMA journal_mode = WAL; BEGIN IMMEDIATE;").ok());
    const std::vector<store::MigrationStep> v2 = {store::SchemaMigrations()[0],
                                                  store::SchemaMigrations()[1]};
    Status st = store::RunMigrations(*db, 0, v2);
    ASSERT_TRUE(st.ok()) << st.message();
    ASSERT_TRUE(
        db->Exec("PRAGMA application_id = " + std::to_string(kStoreApplicationId) + "; COMMIT;")
            .ok());
  }
  {
    auto rw = OpenOrDie(path);  // migrates
    ASSERT_NE(rw, nullptr);
  }
  RawDb raw(path);
  EXPECT_EQ(raw.One("PRAGMA user_version").num, kStoreSchemaVersion);
  EXPECT_EQ(raw.One("SELECT count(*) FROM checkpoints").num, 0);
  EXPECT_EQ(raw.One("PRAGMA integrity_check").text, "ok");
}

TEST(StoreMigrationV3, AVersionTwoDbWithJobsIsReadOnlyWithoutResumePointsThenMigrated) {
  TempDir dir;
  const std::string path = dir.File("v2.db");
  const NewJob job = MakeNewJob({{"lambda", 0.5}}, 1, 10);
  {
    auto s = OpenOrDie(path);
    ASSERT_NE(s, nullptr);
    ASSERT_TRUE(s->PutSweep(MakeSweep("s", 1)).ok());
    ASSERT_TRUE(s->AddSweepJobs("s", {job}).ok());
    ASSERT_TRUE(s->JobAssigned(job.id, 1, "w").ok());
    const auto c = Curve(0, 4);
    ASSERT_TRUE(s->AppendCurve(job.id, c.data(), c.size()).ok());
    ASSERT_TRUE(s->Flush().ok());
  }
  {
    // Back to schema 2, the way a build of schema 2 left it.
    RawDb raw(path, /*read_only=*/false);
    raw.Exec(
        "DROP TABLE checkpoints; DROP TABLE attempt_failures; DROP TABLE sweep_tags; "
        "DROP TABLE sweep_counts; DROP TABLE sweep_worker_done; "
        "ALTER TABLE sweeps DROP COLUMN note; ALTER TABLE sweeps DROP COLUMN claimed_at; "
        "ALTER TABLE jobs DROP COLUMN started_at; ALTER TABLE workers DROP COLUMN sweep; "
        "PRAGMA user_version = 2;");
  }
  {
    auto ro = OpenReaderOrDie(path);
    ASSERT_NE(ro, nullptr);
    auto states = ro->LoadSweepJobStates("s");
    ASSERT_TRUE(states.ok()) << states.status().message();
    ASSERT_EQ(states->size(), 1u);
    EXPECT_EQ((*states)[0].resume_at, 0);
    auto n = ro->CheckpointCount("s");
    ASSERT_TRUE(n.ok());
    EXPECT_EQ(*n, 0);
  }
  {
    auto rw = OpenOrDie(path);
    ASSERT_NE(rw, nullptr);
    ASSERT_TRUE(rw->SaveCheckpoint(job.id, 4, 0xabc, {1, 2, 3}).ok());
    ASSERT_TRUE(rw->Flush().ok());
  }
  RawDb raw(path);
  EXPECT_EQ(raw.One("PRAGMA user_version").num, kStoreSchemaVersion);
  EXPECT_EQ(RowsOf(raw, job.id), 4);
  EXPECT_EQ(raw.One("SELECT next_episode FROM checkpoints").num, 4);
}

class StoreCheckpoints : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.File("r.db");
    store_ = OpenOrDie(path_);
    ASSERT_NE(store_, nullptr);
    ASSERT_TRUE(store_->PutSweep(MakeSweep("s", 2)).ok());
    for (int seed = 0; seed < 2; ++seed) jobs_.push_back(MakeNewJob({{"lambda", 0.5}}, seed, 10));
    ASSERT_TRUE(store_->AddSweepJobs("s", jobs_).ok());
    id_ = jobs_[0].id;
    ASSERT_TRUE(store_->JobAssigned(id_, 1, "w1").ok());
    const auto c = Curve(0, 6);
    ASSERT_TRUE(store_->AppendCurve(id_, c.data(), c.size()).ok());
    ASSERT_TRUE(store_->SaveCheckpoint(id_, 6, 0x0123456789abcdefULL, record_).ok());
  }
  StoredJob Stored() {
    auto states = store_->LoadSweepJobStates("s");
    EXPECT_TRUE(states.ok()) << states.status().message();
    for (const auto& j : *states)
      if (j.id == id_) return j;
    return {};
  }

  TempDir dir_;
  std::string path_;
  std::unique_ptr<ResultsWriter> store_;
  std::vector<NewJob> jobs_;
  std::string id_;
  std::vector<uint8_t> record_ = {0, 1, 2, 250, 0, 7};  // NUL bytes included
};

TEST_F(StoreCheckpoints, SavedWithTheRowsAndLoadedBack) {
  ASSERT_TRUE(store_->Flush().ok());
  auto c = store_->LoadCheckpoint(id_);
  ASSERT_TRUE(c.ok()) << c.status().message();
  ASSERT_TRUE(c->has_value());
  EXPECT_EQ((*c)->next_episode, 6);
  EXPECT_EQ((*c)->digest_state, 0x0123456789abcdefULL);
  EXPECT_EQ((*c)->record, record_);
  const StoredJob j = Stored();
  EXPECT_EQ(j.resume_at, 6);
  EXPECT_EQ(j.resume_digest, 0x0123456789abcdefULL);
  auto n = store_->CheckpointCount("s");
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(*n, 1);
  auto none = store_->LoadCheckpoint(jobs_[1].id);
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->has_value());
  // A later one replaces it.
  const auto more = Curve(6, 2);
  ASSERT_TRUE(store_->AppendCurve(id_, more.data(), more.size()).ok());
  ASSERT_TRUE(store_->SaveCheckpoint(id_, 8, 5, {9}).ok());
  ASSERT_TRUE(store_->Flush().ok());
  EXPECT_EQ(Stored().resume_at, 8);
  RawDb raw(path_);
  EXPECT_EQ(raw.One("SELECT count(*) FROM checkpoints").num, 1);
  EXPECT_EQ(store_->SaveCheckpoint(id_, 0, 5, {9}).code(), Status::Code::kInvalidArgument);
}

TEST_F(StoreCheckpoints, RetryKeepsTheRowsBelowTheResumePointAndTheCheckpoint) {
  const auto after = Curve(6, 2);  // rows of the attempt past the checkpoint
  ASSERT_TRUE(store_->AppendCurve(id_, after.data(), after.size()).ok());
  ASSERT_TRUE(store_->JobRetry(id_, 1, "worker w1 lost", 6).ok());
  ASSERT_TRUE(store_->Flush().ok());
  {
    RawDb raw(path_);
    EXPECT_EQ(RowsOf(raw, id_), 6);
    EXPECT_EQ(raw.One("SELECT max(episode) FROM curve WHERE job_id = '" + id_ + "'").num, 5);
  }
  EXPECT_EQ(Stored().resume_at, 6);
  EXPECT_EQ(Stored().state, JobState::kPending);
  // The next attempt starts at 6: its assignment keeps the rows before it, deletes the
  // rest (left by a half-reported attempt).
  ASSERT_TRUE(store_->JobAssigned(id_, 2, "w2", 6).ok());
  ASSERT_TRUE(store_->AppendCurve(id_, after.data(), 1).ok());
  ASSERT_TRUE(store_->JobAssigned(id_, 3, "w3", 6).ok());
  const auto rest = Curve(6, 4);
  ASSERT_TRUE(store_->AppendCurve(id_, rest.data(), rest.size()).ok());
  ASSERT_TRUE(store_->JobDone(id_, 7, 0.5).ok());
  ASSERT_TRUE(store_->Flush().ok());
  RawDb raw(path_);
  EXPECT_EQ(RowsOf(raw, id_), 10);
  EXPECT_EQ(raw.One("SELECT count(*) FROM checkpoints").num, 0);  // done: dropped
}

TEST_F(StoreCheckpoints, RetryFromZeroDropsTheRowsAndTheCheckpoint) {
  ASSERT_TRUE(store_->JobRetry(id_, 1, "curve digest mismatch", 0).ok());
  ASSERT_TRUE(store_->Flush().ok());
  RawDb raw(path_);
  EXPECT_EQ(RowsOf(raw, id_), 0);
  EXPECT_EQ(raw.One("SELECT count(*) FROM checkpoints").num, 0);
  EXPECT_EQ(Stored().resume_at, 0);
}

TEST_F(StoreCheckpoints, FailedKeepsOnlyWhatItIsTold) {
  ASSERT_TRUE(store_->JobFailed(id_, 3, "failed for good").ok());
  ASSERT_TRUE(store_->Flush().ok());
  RawDb raw(path_);
  EXPECT_EQ(RowsOf(raw, id_), 0);
  EXPECT_EQ(raw.One("SELECT count(*) FROM checkpoints").num, 0);
}

TEST_F(StoreCheckpoints, DropCheckpointKeepsTheRows) {
  ASSERT_TRUE(store_->DropCheckpoint(id_).ok());
  ASSERT_TRUE(store_->Flush().ok());
  RawDb raw(path_);
  EXPECT_EQ(RowsOf(raw, id_), 6);
  EXPECT_EQ(raw.One("SELECT count(*) FROM checkpoints").num, 0);
  EXPECT_EQ(Stored().resume_at, 0);
}

}  // namespace
}  // namespace dpw
