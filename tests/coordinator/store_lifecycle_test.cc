// The results store's sweep lifecycle (schema 4): notes, tags, deleting a sweep without
// touching the others, per-sweep counts, and the 3 → 4 migration.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "coordinator/store/results_writer.h"
#include "coordinator/store/schema.h"
#include "coordinator/store/sqlite_handle.h"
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
using store_test::Rows;
using store_test::TempDir;

// Everything stored about sweep `s` that another sweep's deletion must leave as it is.
std::string SweepDump(const std::string& path, const std::string& s) {
  RawDb db(path);
  const std::string q = "'" + s + "'";
  return Dump(db, "SELECT * FROM sweeps WHERE name = " + q) +
         Dump(db, "SELECT * FROM sweep_jobs WHERE sweep = " + q + " ORDER BY position") +
         Dump(db,
              "SELECT j.* FROM jobs AS j JOIN sweep_jobs AS sj ON sj.job_id = j.id WHERE "
              "sj.sweep = " +
                  q + " ORDER BY j.key") +
         Dump(db,
              "SELECT c.* FROM curve_rows AS c JOIN jobs AS j ON j.key = c.job JOIN "
              "sweep_jobs AS sj ON sj.job_id = j.id WHERE sj.sweep = " +
                  q + " ORDER BY c.job, c.episode") +
         Dump(db,
              "SELECT c.job, c.next_episode FROM checkpoints AS c JOIN jobs AS j ON j.key = "
              "c.job JOIN sweep_jobs AS sj ON sj.job_id = j.id WHERE sj.sweep = " +
                  q) +
         Dump(db, "SELECT * FROM cell_final WHERE sweep = " + q + " ORDER BY cell") +
         Dump(db, "SELECT * FROM sweep_tags WHERE sweep = " + q);
}

class StoreLifecycle : public ::testing::Test {
 protected:
  // Sweeps "a" (λ 0 and 0.5, 3 seeds) and "b" (λ 0.5 and 1, 3 seeds) share the λ 0.5
  // jobs; every job is done with 5 curve rows but one of "a"'s own, which holds a
  // checkpoint; both sweeps have tags and "b" a note.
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
          jobs.push_back(MakeNewJob({{"lambda", lambda}}, seed, 5));
      ASSERT_TRUE(store_->AddSweepJobs(s, jobs).ok());
      for (const auto& j : jobs) all_[j.id] = j;
      (s == "a" ? a_ : b_) = jobs;
    }
    for (const auto& [id, j] : all_) {
      ASSERT_TRUE(store_->JobAssigned(id, 1, "w").ok());
      std::vector<EpisodeStats> rows;
      for (int e = 0; e < 5; ++e) rows.push_back(Ep(e, e + static_cast<double>(j.job.seed)));
      if (id == a_[0].id) {  // unfinished, with a checkpoint after 3 episodes
        ASSERT_TRUE(store_->AppendCurve(id, rows.data(), 3).ok());
        ASSERT_TRUE(store_->SaveCheckpoint(id, 3, 7, {1, 2, 3}).ok());
        continue;
      }
      ASSERT_TRUE(store_->AppendCurve(id, rows.data(), rows.size()).ok());
      ASSERT_TRUE(store_->JobDone(id, 1, 0.1).ok());
    }
    ASSERT_TRUE(store_->Flush().ok());
    ASSERT_TRUE(store_->AddSweepTags("a", {"fig1"}).ok());
    ASSERT_TRUE(store_->AddSweepTags("b", {"fig1", "keep"}).ok());
    ASSERT_TRUE(store_->SetSweepNote("b", "the other one").ok());
  }

  TempDir dir_;
  std::string path_;
  std::unique_ptr<ResultsWriter> store_;
  std::vector<NewJob> a_, b_;
  std::map<std::string, NewJob> all_;
};

TEST_F(StoreLifecycle, NotesAndTagsAreKeptListedAndRemoved) {
  auto list = store_->ListSweeps();
  ASSERT_TRUE(list.ok()) << list.status().message();
  ASSERT_EQ(list->size(), 2u);
  EXPECT_EQ((*list)[0].tags, (std::vector<std::string>{"fig1"}));
  EXPECT_EQ((*list)[1].tags, (std::vector<std::string>{"fig1", "keep"}));
  EXPECT_EQ((*list)[1].note, "the other one");
  EXPECT_EQ((*list)[0].note, "");
  ASSERT_TRUE(store_->AddSweepTags("a", {"zeta", "fig1", "alpha"}).ok());  // fig1 once
  ASSERT_TRUE(store_->RemoveSweepTags("b", {"keep", "absent"}).ok());
  ASSERT_TRUE(store_->SetSweepNote("a", "first").ok());
  ASSERT_TRUE(store_->SetSweepNote("b", "").ok());  // cleared
  auto a = store_->GetSweep("a");
  auto b = store_->GetSweep("b");
  ASSERT_TRUE(a.ok() && *a && b.ok() && *b);
  EXPECT_EQ((*a)->tags, (std::vector<std::string>{"alpha", "fig1", "zeta"}));
  EXPECT_EQ((*b)->tags, (std::vector<std::string>{"fig1"}));
  EXPECT_EQ((*a)->note, "first");
  EXPECT_EQ((*b)->note, "");
  {
    RawDb db(path_);
    EXPECT_TRUE(db.One("SELECT note FROM sweeps WHERE name = 'b'").null);
  }
  EXPECT_EQ(store_->SetSweepNote("nope", "x").code(), Status::Code::kNotFound);
  EXPECT_EQ(store_->AddSweepTags("nope", {"x"}).code(), Status::Code::kNotFound);
  EXPECT_EQ(store_->RemoveSweepTags("nope", {"x"}).code(), Status::Code::kNotFound);
}

TEST_F(StoreLifecycle, ProgressOfAllCountsEverySweep) {
  auto all = store_->ProgressOfAll();
  ASSERT_TRUE(all.ok()) << all.status().message();
  ASSERT_EQ(all->size(), 2u);
  EXPECT_EQ(all->at("a").done, 5);
  EXPECT_EQ(all->at("a").running, 1);
  EXPECT_EQ(all->at("b").done, 6);
  EXPECT_EQ(all->at("b").pending + all->at("b").failed, 0);
}

TEST_F(StoreLifecycle, DeleteRemovesOnlyWhatNoOtherSweepHolds) {
  auto f = store_->Footprint("a");
  ASSERT_TRUE(f.ok()) << f.status().message();
  EXPECT_EQ(f->jobs, 6);
  EXPECT_EQ(f->own_jobs, 3);            // the λ 0 jobs; the λ 0.5 ones are b's too
  EXPECT_EQ(f->curve_rows, 3 + 2 * 5);  // the unfinished one has 3
  const std::string b_before = SweepDump(path_, "b");
  ASSERT_FALSE(b_before.empty());

  auto removed = store_->DeleteSweep("a", nullptr);
  ASSERT_TRUE(removed.ok()) << removed.status().message();
  EXPECT_EQ(removed->own_jobs, 3);
  EXPECT_EQ(removed->curve_rows, 13);

  EXPECT_EQ(SweepDump(path_, "b"), b_before);  // the other sweep exactly as it was
  RawDb db(path_);
  EXPECT_EQ(db.One("SELECT count(*) FROM sweeps WHERE name = 'a'").num, 0);
  EXPECT_EQ(db.One("SELECT count(*) FROM sweep_jobs WHERE sweep = 'a'").num, 0);
  EXPECT_EQ(db.One("SELECT count(*) FROM sweep_tags WHERE sweep = 'a'").num, 0);
  EXPECT_EQ(db.One("SELECT count(*) FROM jobs").num, 6);  // b's six, the shared included
  EXPECT_EQ(db.One("SELECT count(*) FROM curve_rows").num, 30);
  EXPECT_EQ(db.One("SELECT count(*) FROM checkpoints").num, 0);
  EXPECT_TRUE(db.Query("PRAGMA foreign_key_check").empty());
  EXPECT_EQ(db.One("PRAGMA integrity_check").text, "ok");
  for (const auto& j : a_) {
    const bool shared = j.job.params.values().at("lambda") == ParamValue(0.5);
    EXPECT_EQ(db.One("SELECT count(*) FROM jobs WHERE id = '" + j.id + "'").num, shared ? 1 : 0);
  }
  auto results = store_->CellResults("b");
  ASSERT_TRUE(results.ok());
  EXPECT_EQ(results->size(), 2u);
  EXPECT_EQ(store_->GetSweep("a").value(), std::nullopt);
  EXPECT_EQ(store_->DeleteSweep("a", nullptr).status().code(), Status::Code::kNotFound);
}

TEST_F(StoreLifecycle, DeleteRefusedByTheCheckLeavesEverything) {
  const std::string a_before = SweepDump(path_, "a");
  auto st = store_->DeleteSweep("a", [](const SweepRecord& r) {
    return r.name == "a" ? Status::InvalidArgument("running") : Status::Ok();
  });
  EXPECT_EQ(st.status().code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(SweepDump(path_, "a"), a_before);
  // The store still writes after the rolled-back transaction.
  ASSERT_TRUE(store_->JobDone(a_[0].id, 1, 0.1).ok());
  ASSERT_TRUE(store_->Flush().ok());
}

TEST_F(StoreLifecycle, DeletingBothSweepsEmptiesTheDb) {
  ASSERT_TRUE(store_->DeleteSweep("b", nullptr).ok());
  ASSERT_TRUE(store_->DeleteSweep("a", nullptr).ok());
  RawDb db(path_);
  for (const char* t : {"sweeps", "sweep_jobs", "jobs", "curve_rows", "checkpoints", "sweep_tags"})
    EXPECT_EQ(db.One(std::string("SELECT count(*) FROM ") + t).num, 0) << t;
}

// A schema-3 DB (this build's steps 0–2) with a worker whose recorded jobs_done lagged.
TEST(StoreMigrationV4, JobsDoneIsRecountedAndNewColumnsAreEmpty) {
  TempDir dir;
  const std::string path = dir.File("v3.db");
  ASSERT_TRUE(store_test::MakeDbOfVersion(path, 3));
  {
    RawDb raw(path, /*read_only=*/false);
    ASSERT_EQ(raw.One("PRAGMA user_version").num, 3);
    raw.Exec(
        "INSERT INTO sweeps(name, task, spec, n_jobs, state, created_at) VALUES ('old', "
        "'treasure_hunt', 'spec', 2, 'done', '2026-01-01T00:00:00.000Z');"
        "INSERT INTO jobs(id, task, seed, episodes, params, state, worker) VALUES "
        "('j1', 'treasure_hunt', 0, 1, '{}', 'done', 'w'), "
        "('j2', 'treasure_hunt', 1, 1, '{}', 'done', 'w'), "
        "('j3', 'treasure_hunt', 2, 1, '{}', 'failed', 'w');"
        "INSERT INTO workers(id, jobs_done) VALUES ('w', 0);");
  }
  {
    auto ro = OpenReaderOrDie(path);  // reads v3 as it is
    ASSERT_NE(ro, nullptr);
    auto s = ro->GetSweep("old");
    ASSERT_TRUE(s.ok() && *s);
    EXPECT_TRUE((*s)->tags.empty());
    EXPECT_TRUE(std::isnan((*s)->run_seconds));
    auto a = ro->Activity("old", 15);
    ASSERT_TRUE(a.ok()) << a.status().message();
    auto w = ro->SweepWorkers("old", 15);
    ASSERT_TRUE(w.ok()) << w.status().message();
  }
  { ASSERT_NE(OpenOrDie(path), nullptr); }  // migrates
  RawDb raw(path);
  EXPECT_EQ(raw.One("PRAGMA user_version").num, kStoreSchemaVersion);
  EXPECT_EQ(raw.One("SELECT jobs_done FROM workers WHERE id = 'w'").num, 2);
  EXPECT_TRUE(raw.One("SELECT note FROM sweeps").null);
  EXPECT_TRUE(raw.One("SELECT claimed_at FROM sweeps").null);
}

}  // namespace
}  // namespace dpw
