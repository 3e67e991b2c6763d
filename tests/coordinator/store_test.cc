// The results store: schema, sweeps and jobs, the hot path, the statistics views and
// refusal of foreign files.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "coordinator/store/results_store.h"
#include "coordinator/store/schema.h"
#include "coordinator/store/sqlite_handle.h"
#include "coordinator/stats/student_t.h"
#include "tests/coordinator/store_test_util.h"

namespace dpw {
namespace {

using store_test::Ep;
using store_test::MakeNewJob;
using store_test::MakeSweep;
using store_test::OpenOrDie;
using store_test::RawDb;
using store_test::ReadBytes;
using store_test::Rows;
using store_test::TempDir;
using store_test::WriteBytes;
using Mode = ResultsStore::Mode;

constexpr int64_t kOurAppId = kStoreApplicationId;

std::vector<std::string> Names(RawDb& db, const std::string& type) {
  std::vector<std::string> out;
  for (const auto& r :
       db.Query("SELECT name FROM sqlite_master WHERE type = '" + type + "' ORDER BY name"))
    out.push_back(r[0].text);
  return out;
}

std::vector<std::string> Columns(RawDb& db, const std::string& table) {
  std::vector<std::string> out;
  for (const auto& r : db.Query("PRAGMA table_info(" + table + ")")) out.push_back(r[1].text);
  return out;
}

// ---------------------------------------------------------------- schema

TEST(StoreSchema, NewFileGetsTablesViewsAndPragmas) {
  TempDir dir;
  const std::string path = dir.File("r.db");
  { ASSERT_NE(OpenOrDie(path), nullptr); }
  RawDb db(path);
  EXPECT_EQ(db.One("PRAGMA journal_mode").text, "wal");
  EXPECT_EQ(static_cast<int64_t>(db.One("PRAGMA application_id").num), kOurAppId);
  EXPECT_EQ(static_cast<int64_t>(db.One("PRAGMA user_version").num), kStoreSchemaVersion);
  EXPECT_EQ(Names(db, "table"),
            (std::vector<std::string>{"attempt_failures", "checkpoints", "curve_rows", "jobs",
                                      "sweep_counts", "sweep_jobs", "sweep_tags",
                                      "sweep_worker_done", "sweeps", "t95", "workers"}));
  EXPECT_EQ(Names(db, "view"),
            (std::vector<std::string>{"cell_final", "curve", "curve_stats", "job_final"}));
  EXPECT_EQ(Columns(db, "sweeps"),
            (std::vector<std::string>{"name", "task", "spec", "n_jobs", "state", "created_at",
                                      "finished_at", "coordinator_host", "coordinator_pid",
                                      "heartbeat_at", "note", "claimed_at"}));
  EXPECT_EQ(
      Columns(db, "jobs"),
      (std::vector<std::string>{
          "key",           "id",       "task",      "seed",       "episodes",      "lambda",
          "lambda_action", "C",        "alpha",     "gamma",      "init",          "q_init",
          "state_rule",    "variant",  "max_steps", "eval_every", "eval_episodes", "params",
          "state",         "attempts", "failures",  "worker",     "assigned_at",   "finished_at",
          "cpu_seconds",   "error",    "digest",    "started_at"}));
  EXPECT_EQ(Columns(db, "sweep_jobs"),
            (std::vector<std::string>{"sweep", "job_id", "position", "cell"}));
  // Schema 5: the views end with every parameter of every task.
  auto with_params = [](std::vector<std::string> cols) {
    for (const auto& p : store::ViewParamColumns()) cols.push_back(p);
    return cols;
  };
  EXPECT_EQ(Columns(db, "curve"), with_params({"job_id", "episode", "train_return", "test_return",
                                               "steps", "n_states", "n_actions", "task", "seed"}));
  EXPECT_EQ(Columns(db, "workers"),
            (std::vector<std::string>{"id", "host", "pid", "slots", "version", "jobs_done",
                                      "first_seen", "last_seen", "set_aside", "sweep"}));
  EXPECT_EQ(Columns(db, "curve_stats"),
            with_params({"sweep", "cell", "episode", "n", "mean", "stddev", "ci95", "n_test",
                         "mean_test", "stddev_test", "ci95_test", "task"}));
  EXPECT_EQ(Columns(db, "job_final"),
            with_params({"job_id", "seed", "episodes", "final_mean", "final_test", "n_states",
                         "n_actions", "state", "cpu_seconds", "task"}));
  EXPECT_EQ(Columns(db, "cell_final"),
            with_params({"sweep", "cell", "first_position", "seeds_done", "mean", "stddev", "ci95",
                         "n_test", "mean_test", "stddev_test", "ci95_test", "task", "episodes",
                         "params"}));
  EXPECT_EQ(db.One("SELECT count(*), min(df), max(df) FROM t95").num, 1000);
  EXPECT_EQ(db.One("PRAGMA integrity_check").text, "ok");
  // Rows of an unknown job are refused; the connection enforces foreign keys as well.
  auto store = OpenOrDie(path);
  const EpisodeStats e = Ep(0, 1.0);
  const Status st = store->AppendCurve("no-such-job", &e, 1);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("job no-such-job: not stored"), std::string::npos) << st.message();
  EXPECT_EQ(db.One("PRAGMA foreign_keys").num, 0);  // off by default in a raw connection
  RawDb fk(path, /*read_only=*/false);
  fk.Exec("PRAGMA foreign_keys = ON");
  EXPECT_FALSE(fk.TryExec("INSERT INTO curve_rows VALUES (999999, 0, 1.0, NULL, 1, 1, 1)"));
}

TEST(StoreSchema, ReopenKeepsDataAndVersion) {
  TempDir dir;
  const std::string path = dir.File("r.db");
  const NewJob j = MakeNewJob({{"lambda", 0.5}}, 3, 2);
  {
    auto s = OpenOrDie(path);
    ASSERT_TRUE(s->PutSweep(MakeSweep("a", 1)).ok());
    ASSERT_TRUE(s->AddSweepJobs("a", {j}).ok());
    ASSERT_TRUE(s->JobAssigned(j.id, 1, "w1").ok());
    const EpisodeStats rows[] = {Ep(0, 1.0), Ep(1, 2.0)};
    ASSERT_TRUE(s->AppendCurve(j.id, rows, 2).ok());
    ASSERT_TRUE(s->JobDone(j.id, 0xabcdef, 0.25).ok());
    ASSERT_TRUE(s->Flush().ok());
  }
  for (int round = 0; round < 2; ++round) {
    auto s = OpenOrDie(path, round == 0 ? Mode::kReadWrite : Mode::kReadOnly);
    ASSERT_NE(s, nullptr);
    auto p = s->Progress("a");
    ASSERT_TRUE(p.ok()) << p.status().message();
    EXPECT_EQ(p->done, 1);
    EXPECT_EQ(p->episodes_stored, 2);
    EXPECT_DOUBLE_EQ(p->cpu_seconds, 0.25);
  }
  RawDb db(path);
  EXPECT_EQ(static_cast<int64_t>(db.One("PRAGMA user_version").num), kStoreSchemaVersion);
  EXPECT_EQ(static_cast<int64_t>(db.One("PRAGMA application_id").num), kOurAppId);
  EXPECT_EQ(db.One("SELECT digest FROM jobs").text, "0000000000abcdef");
  EXPECT_EQ(db.One("SELECT count(*) FROM t95").num, 1000);  // not inserted twice
}

TEST(StoreMigrations, RunnerAppliesStepsInOrderAndSetsVersion) {
  auto db = store::Db::Open(":memory:", SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  ASSERT_TRUE(db.ok());
  std::vector<int> ran;
  std::vector<store::MigrationStep> steps;
  for (int k = 0; k < 4; ++k) {
    steps.push_back([k, &ran](const store::Db& d) -> Status {
      auto v = d.QueryInt("PRAGMA user_version");
      if (!v.ok()) return v.status();
      if (*v != k)
        return Status::Internal("step " + std::to_string(k) + " saw version " + std::to_string(*v));
      ran.push_back(k);
      return d.Exec("CREATE TABLE IF NOT EXISTS t" + std::to_string(k) + "(x)");
    });
  }
  ASSERT_TRUE(db->Exec("BEGIN; PRAGMA user_version = 1;").ok());
  Status st = store::RunMigrations(db.value(), 1, steps);
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_TRUE(db->Exec("COMMIT").ok());
  EXPECT_EQ(ran, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(*db->QueryInt("PRAGMA user_version"), 4);
  EXPECT_EQ(*db->QueryInt("SELECT count(*) FROM sqlite_master WHERE name LIKE 't%'"), 3);

  // Up to date: nothing runs. A failing step stops the run with its error.
  ran.clear();
  EXPECT_TRUE(store::RunMigrations(db.value(), 4, steps).ok());
  EXPECT_TRUE(ran.empty());
  steps[2] = [](const store::Db&) { return Status::Internal("step 2 broke"); };
  ASSERT_TRUE(db->Exec("BEGIN; PRAGMA user_version = 0;").ok());
  st = store::RunMigrations(db.value(), 0, steps);
  EXPECT_EQ(st.message(), "step 2 broke");
  EXPECT_EQ(*db->QueryInt("PRAGMA user_version"), 2);
  ASSERT_TRUE(db->Exec("ROLLBACK").ok());
  EXPECT_FALSE(store::RunMigrations(db.value(), 5, steps).ok());
}

TEST(StoreMigrations, OneStepPerVersionAndOursAtVersionZeroGetsSchema) {
  EXPECT_EQ(store::SchemaMigrations().size(), static_cast<size_t>(kStoreSchemaVersion));
  TempDir dir;
  const std::string path = dir.File("v0.db");
  {
    RawDb raw(path, /*read_only=*/false);
    raw.Exec("PRAGMA application_id = " + std::to_string(kOurAppId));
  }
  { ASSERT_NE(OpenOrDie(path), nullptr); }
  RawDb db(path);
  EXPECT_EQ(static_cast<int64_t>(db.One("PRAGMA user_version").num), kStoreSchemaVersion);
  EXPECT_EQ(db.One("SELECT count(*) FROM sqlite_master WHERE name = 'curve'").num, 1);
}

// ---------------------------------------------------------------- sweeps and jobs

TEST(StoreSweeps, PutIsIdempotentWithSameSpecAndRefusesAnother) {
  TempDir dir;
  auto s = OpenOrDie(dir.File("r.db"));
  ASSERT_TRUE(s->PutSweep(MakeSweep("a", 4, "spec-a")).ok());
  ASSERT_TRUE(s->PutSweep(MakeSweep("b", 2, "spec-b")).ok());
  ASSERT_TRUE(s->SetSweepState("a", "interrupted").ok());
  auto a = s->GetSweep("a");
  ASSERT_TRUE(a.ok() && a->has_value());
  EXPECT_EQ((*a)->state, "interrupted");
  EXPECT_FALSE((*a)->finished_at.empty());
  const std::string created = (*a)->created_at;
  EXPECT_EQ(created.size(), 24u) << created;  // 2024-01-02T03:04:05.678Z
  EXPECT_EQ(created.back(), 'Z');

  ASSERT_TRUE(s->PutSweep(MakeSweep("a", 4, "spec-a")).ok());  // resumed
  a = s->GetSweep("a");
  EXPECT_EQ((*a)->state, "running");
  EXPECT_TRUE((*a)->finished_at.empty());
  EXPECT_EQ((*a)->created_at, created);
  EXPECT_EQ((*a)->spec, "spec-a");
  EXPECT_EQ((*a)->n_jobs, 4);
  EXPECT_EQ((*a)->task, "treasure_hunt");

  const Status other = s->PutSweep(MakeSweep("a", 4, "spec-a changed"));
  EXPECT_EQ(other.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(other.message().find("'a'"), std::string::npos) << other.message();

  auto all = s->ListSweeps();
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->size(), 2u);
  EXPECT_EQ((*all)[0].name, "a");
  EXPECT_EQ((*all)[1].name, "b");
  auto none = s->GetSweep("zzz");
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->has_value());

  EXPECT_EQ(s->SetSweepState("a", "bogus").code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(s->SetSweepState("zzz", "done").code(), Status::Code::kNotFound);
  ASSERT_TRUE(s->SetSweepState("b", "done").ok());
  EXPECT_EQ((*s->GetSweep("b"))->state, "done");
}

TEST(StoreJobs, AddIsIdempotentAndSharedJobsAreStoredOnce) {
  TempDir dir;
  const std::string path = dir.File("r.db");
  auto s = OpenOrDie(path);
  ASSERT_TRUE(s->PutSweep(MakeSweep("a", 3)).ok());
  ASSERT_TRUE(s->PutSweep(MakeSweep("b", 2, "other")).ok());
  const NewJob j0 = MakeNewJob({{"lambda", 0.0}}, 0, 10);
  const NewJob j1 = MakeNewJob({{"lambda", 0.0}}, 1, 10);
  const NewJob j2 = MakeNewJob({{"lambda", 0.5}}, 0, 10);
  ASSERT_TRUE(s->AddSweepJobs("a", {j0, j1}).ok());
  ASSERT_TRUE(s->AddSweepJobs("a", {j1, j2, j0}).ok());  // only j2 is new
  // j1 in sweep b, found by the grid variant alone.
  NewJob j1b = j1;
  j1b.cell = {{"variant", std::string("plain")}};
  ASSERT_TRUE(s->AddSweepJobs("b", {j1b}).ok());
  ASSERT_TRUE(s->AddSweepJobs("b", {j1b}).ok());

  RawDb db(path);
  EXPECT_EQ(db.One("SELECT count(*) FROM jobs").num, 3);
  EXPECT_EQ(db.One("SELECT count(*) FROM sweep_jobs").num, 4);
  Rows order = db.Query(
      "SELECT job_id, position, cell FROM sweep_jobs WHERE sweep = 'a' "
      "ORDER BY position");
  ASSERT_EQ(order.size(), 3u);
  EXPECT_EQ(order[0][0].text, j0.id);
  EXPECT_EQ(order[1][0].text, j1.id);
  EXPECT_EQ(order[2][0].text, j2.id);
  EXPECT_EQ(order[2][1].num, 2);
  EXPECT_EQ(order[2][2].text, "{\"lambda\":0.5}");
  EXPECT_EQ(db.One("SELECT cell FROM sweep_jobs WHERE sweep = 'b'").text,
            "{\"variant\":\"plain\"}");

  EXPECT_EQ(s->AddSweepJobs("nope", {j0}).code(), Status::Code::kNotFound);
  NewJob bad = j0;
  bad.id = "0123";
  EXPECT_EQ(s->AddSweepJobs("a", {bad}).code(), Status::Code::kInvalidArgument);
}

TEST(StoreJobs, ParameterColumnsParamsJsonAndCanonicalCell) {
  TempDir dir;
  const std::string path = dir.File("r.db");
  auto s = OpenOrDie(path);
  ASSERT_TRUE(s->PutSweep(MakeSweep("a", 1)).ok());
  const NewJob j = MakeNewJob({{"variant", std::string("hole")}, {"lambda", 0.25}, {"C", 2.0}}, 7,
                              300, {{"lambda_action", 0.125}, {"max_steps", int64_t{40}}});
  ASSERT_TRUE(s->AddSweepJobs("a", {j}).ok());
  RawDb db(path);
  Rows r = db.Query(
      "SELECT task, seed, episodes, lambda, lambda_action, C, alpha, gamma, init, q_init, "
      "state_rule, variant, max_steps, eval_every, eval_episodes, typeof(max_steps), "
      "typeof(lambda), state, attempts, failures, json_extract(params, '$.room_size'), "
      "json_extract(params, '$.lambda_action') FROM jobs");
  ASSERT_EQ(r.size(), 1u);
  const auto& c = r[0];
  EXPECT_EQ(c[0].text, "treasure_hunt");
  EXPECT_EQ(c[1].num, 7);
  EXPECT_EQ(c[2].num, 300);
  EXPECT_EQ(c[3].num, 0.25);
  EXPECT_EQ(c[4].num, 0.125);
  EXPECT_EQ(c[5].num, 2.0);
  EXPECT_EQ(c[6].num, 0.15);
  EXPECT_EQ(c[7].num, 0.85);
  EXPECT_EQ(c[8].num, 1);
  EXPECT_EQ(c[9].num, 0.0);
  EXPECT_EQ(c[10].text, "global");
  EXPECT_EQ(c[11].text, "hole");
  EXPECT_EQ(c[12].num, 40);
  EXPECT_EQ(c[13].num, 0);
  EXPECT_EQ(c[14].num, 10);
  EXPECT_EQ(c[15].text, "integer");
  EXPECT_EQ(c[16].text, "real");
  EXPECT_EQ(c[17].text, "pending");
  EXPECT_EQ(c[18].num, 0);
  EXPECT_EQ(c[19].num, 0);
  EXPECT_EQ(c[20].num, 15.0);
  EXPECT_EQ(c[21].num, 0.125);
  // Every parameter is in params; the cell is canonical (keys sorted, no spaces).
  EXPECT_EQ(db.One("SELECT count(*) FROM jobs, json_each(jobs.params)").num,
            static_cast<double>(j.job.params.values().size()));
  EXPECT_EQ(db.One("SELECT cell FROM sweep_jobs").text,
            "{\"C\":2.0,\"lambda\":0.25,\"variant\":\"hole\"}");
}

TEST(StoreJobs, LoadRoundTripsJobsWithTheirStates) {
  TempDir dir;
  const std::string path = dir.File("r.db");
  std::vector<NewJob> jobs;
  for (int seed = 0; seed < 4; ++seed)
    jobs.push_back(MakeNewJob({{"lambda", 0.5}}, seed, 5,
                              {{"lambda_action", 0.25}, {"variant", std::string("noise")}}));
  {
    auto s = OpenOrDie(path);
    ASSERT_TRUE(s->PutSweep(MakeSweep("a", 4)).ok());
    ASSERT_TRUE(s->AddSweepJobs("a", jobs).ok());
    ASSERT_TRUE(s->JobAssigned(jobs[1].id, 1, "w").ok());
    ASSERT_TRUE(s->JobAssigned(jobs[2].id, 1, "w").ok());
    ASSERT_TRUE(s->JobRetry(jobs[2].id, 1, "worker lost").ok());
    ASSERT_TRUE(s->JobAssigned(jobs[2].id, 2, "w").ok());
    ASSERT_TRUE(s->JobDone(jobs[2].id, 1, 0.5).ok());
    ASSERT_TRUE(s->JobAssigned(jobs[3].id, 1, "w").ok());
    ASSERT_TRUE(s->JobFailed(jobs[3].id, 3, "boom").ok());
    ASSERT_TRUE(s->Flush().ok());
  }
  auto s = OpenOrDie(path, Mode::kReadOnly);
  auto loaded = s->LoadSweepJobs("a", store_test::Schema);
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  ASSERT_EQ(loaded->size(), 4u);
  const JobState states[] = {JobState::kPending, JobState::kRunning, JobState::kDone,
                             JobState::kFailed};
  const int64_t attempts[] = {0, 1, 2, 1}, failures[] = {0, 0, 1, 3};
  for (size_t i = 0; i < 4; ++i) {
    const StoredJob& sj = (*loaded)[i];
    EXPECT_EQ(sj.id, jobs[i].id);
    EXPECT_EQ(sj.job.task, jobs[i].job.task);
    EXPECT_EQ(sj.job.seed, jobs[i].job.seed);
    EXPECT_EQ(sj.job.episodes, jobs[i].job.episodes);
    EXPECT_EQ(sj.job.params.values(), jobs[i].job.params.values());
    EXPECT_EQ(sj.job.params.Real("lambda_action"), 0.25);
    EXPECT_EQ(sj.state, states[i]) << i;
    EXPECT_EQ(sj.attempts, attempts[i]) << i;
    EXPECT_EQ(sj.failures, failures[i]) << i;
  }
  EXPECT_EQ((*loaded)[2].error, "worker lost");
  EXPECT_EQ((*loaded)[3].error, "boom");
  EXPECT_EQ(std::string(JobStateName(JobState::kFailed)), "failed");
  EXPECT_EQ(s->LoadSweepJobs("nope", store_test::Schema).status().code(), Status::Code::kNotFound);
  auto unknown =
      s->LoadSweepJobs("a", [](const std::string&) -> const TaskSchema* { return nullptr; });
  EXPECT_EQ(unknown.status().code(), Status::Code::kInvalidArgument);
}

TEST(StoreJobs, LoadReportsCorruptParams) {
  TempDir dir;
  const std::string path = dir.File("r.db");
  const NewJob j = MakeNewJob({{"lambda", 0.5}}, 0, 5);
  {
    auto s = OpenOrDie(path);
    ASSERT_TRUE(s->PutSweep(MakeSweep("a", 1)).ok());
    ASSERT_TRUE(s->AddSweepJobs("a", {j}).ok());
  }
  for (const std::string params : {"{not json", "[1, 2]", "{\"lambda\": 0.75}"}) {
    {
      RawDb raw(path, /*read_only=*/false);
      raw.Exec("UPDATE jobs SET params = '" + params + "'");
    }
    auto s = OpenOrDie(path, Mode::kReadOnly);
    auto loaded = s->LoadSweepJobs("a", store_test::Schema);
    EXPECT_EQ(loaded.status().code(), Status::Code::kCorruption) << params;
    EXPECT_NE(loaded.status().message().find(j.id), std::string::npos) << loaded.status().message();
  }
}

// ---------------------------------------------------------------- hot path

class StoreHotPath : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.File("r.db");
    store_ = OpenOrDie(path_);
    ASSERT_NE(store_, nullptr);
    ASSERT_TRUE(store_->PutSweep(MakeSweep("s", 3)).ok());
    for (int seed = 0; seed < 3; ++seed) jobs_.push_back(MakeNewJob({{"lambda", 0.5}}, seed, 4));
    ASSERT_TRUE(store_->AddSweepJobs("s", jobs_).ok());
  }
  std::vector<EpisodeStats> Curve(int n, double base) {
    std::vector<EpisodeStats> c;
    for (int e = 0; e < n; ++e) c.push_back(Ep(e, base + e, e % 2 ? base : NAN));
    return c;
  }
  SweepProgress Progress() {
    auto p = store_->Progress("s");
    EXPECT_TRUE(p.ok()) << p.status().message();
    return p.ok() ? *p : SweepProgress{};
  }

  TempDir dir_;
  std::string path_;
  std::unique_ptr<ResultsStore> store_;
  std::vector<NewJob> jobs_;
};

TEST_F(StoreHotPath, AssignedRowsDone) {
  const std::string& id = jobs_[0].id;
  ASSERT_TRUE(store_->JobAssigned(id, 1, "w1").ok());
  const auto curve = Curve(4, 10.0);
  ASSERT_TRUE(store_->AppendCurve(id, curve.data(), 2).ok());
  SweepProgress p = Progress();  // the writer sees its open transaction
  EXPECT_EQ(p.running, 1);
  EXPECT_EQ(p.pending, 2);
  EXPECT_EQ(p.episodes_stored, 2);
  ASSERT_TRUE(store_->AppendCurve(id, curve.data() + 2, 2).ok());
  ASSERT_TRUE(store_->JobDone(id, 0x1234567890abcdefULL, 1.5).ok());
  ASSERT_TRUE(store_->Flush().ok());
  p = Progress();
  EXPECT_EQ(p.done, 1);
  EXPECT_EQ(p.pending, 2);
  EXPECT_EQ(p.running, 0);
  EXPECT_EQ(p.episodes_stored, 4);
  EXPECT_DOUBLE_EQ(p.cpu_seconds, 1.5);

  RawDb db(path_);
  Rows j = db.Query(
      "SELECT state, attempts, worker, digest, cpu_seconds, assigned_at IS NOT NULL, "
      "finished_at IS NOT NULL FROM jobs WHERE id = '" +
      id + "'");
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0][0].text, "done");
  EXPECT_EQ(j[0][1].num, 1);
  EXPECT_EQ(j[0][2].text, "w1");
  EXPECT_EQ(j[0][3].text, "1234567890abcdef");
  EXPECT_EQ(j[0][4].num, 1.5);
  EXPECT_EQ(j[0][5].num, 1);
  EXPECT_EQ(j[0][6].num, 1);
  Rows rows = db.Query(
      "SELECT episode, train_return, test_return, steps, n_states, n_actions "
      "FROM curve WHERE job_id = '" +
      id + "' ORDER BY episode");
  ASSERT_EQ(rows.size(), 4u);
  for (int e = 0; e < 4; ++e) {
    EXPECT_EQ(rows[e][0].num, e);
    EXPECT_EQ(rows[e][1].num, curve[e].train_return);
    EXPECT_EQ(rows[e][2].null, !curve[e].has_test());
    if (curve[e].has_test()) {
      EXPECT_EQ(rows[e][2].num, curve[e].test_return);
    }
    EXPECT_EQ(rows[e][3].num, curve[e].steps);
    EXPECT_EQ(rows[e][4].num, curve[e].n_states);
    EXPECT_EQ(rows[e][5].num, curve[e].n_actions);
  }
  // An episode stored twice is refused; the transaction stays usable.
  const Status dup = store_->AppendCurve(id, curve.data() + 3, 1);
  EXPECT_EQ(dup.code(), Status::Code::kInvalidArgument) << dup.message();
  EXPECT_TRUE(store_->Flush().ok());
}

TEST_F(StoreHotPath, BatchesOfManyRowsAndRemainders) {
  const std::string& id = jobs_[1].id;
  ASSERT_TRUE(store_->JobAssigned(id, 1, "w").ok());
  std::vector<EpisodeStats> curve;
  for (int e = 0; e < 357; ++e) curve.push_back(Ep(e, e * 0.5, NAN, e));
  ASSERT_TRUE(store_->AppendCurve(id, curve.data(), 250).ok());
  ASSERT_TRUE(store_->AppendCurve(id, curve.data() + 250, 107).ok());
  ASSERT_TRUE(store_->Flush().ok());
  RawDb db(path_);
  Rows r = db.Query("SELECT count(*), sum(episode), sum(train_return), max(n_states) FROM curve");
  EXPECT_EQ(r[0][0].num, 357);
  EXPECT_EQ(r[0][1].num, 356 * 357 / 2);
  EXPECT_EQ(r[0][2].num, 0.5 * 356 * 357 / 2);
  EXPECT_EQ(r[0][3].num, 356);
}

TEST_F(StoreHotPath, RetryDeletesRowsAndSetsPending) {
  const std::string& id = jobs_[1].id;
  ASSERT_TRUE(store_->JobAssigned(id, 1, "w1").ok());
  const auto curve = Curve(3, 0.0);
  ASSERT_TRUE(store_->AppendCurve(id, curve.data(), 3).ok());
  ASSERT_TRUE(store_->JobRetry(id, 1, "worker w1 lost").ok());
  ASSERT_TRUE(store_->Flush().ok());
  SweepProgress p = Progress();
  EXPECT_EQ(p.pending, 3);
  EXPECT_EQ(p.episodes_stored, 0);
  {
    RawDb db(path_);
    Rows j =
        db.Query("SELECT state, failures, error, worker IS NULL FROM jobs WHERE id = '" + id + "'");
    EXPECT_EQ(j[0][0].text, "pending");
    EXPECT_EQ(j[0][1].num, 1);
    EXPECT_EQ(j[0][2].text, "worker w1 lost");
    EXPECT_EQ(j[0][3].num, 1);
  }
  // The next attempt starts from nothing; rows of a half-reported attempt are deleted on
  // assignment too.
  ASSERT_TRUE(store_->JobAssigned(id, 2, "w2").ok());
  ASSERT_TRUE(store_->AppendCurve(id, curve.data(), 2).ok());
  ASSERT_TRUE(store_->JobAssigned(id, 3, "w3").ok());
  EXPECT_EQ(Progress().episodes_stored, 0);
  ASSERT_TRUE(store_->AppendCurve(id, curve.data(), 3).ok());
  ASSERT_TRUE(store_->JobDone(id, 7, 0.1).ok());
  ASSERT_TRUE(store_->Flush().ok());
  p = Progress();
  EXPECT_EQ(p.done, 1);
  EXPECT_EQ(p.episodes_stored, 3);
}

TEST_F(StoreHotPath, FailedAndUnknownJobs) {
  ASSERT_TRUE(store_->JobAssigned(jobs_[2].id, 1, "w").ok());
  const auto rows = Curve(3, 1.0);
  ASSERT_TRUE(store_->AppendCurve(jobs_[2].id, rows.data(), rows.size()).ok());
  ASSERT_TRUE(store_->JobFailed(jobs_[2].id, 3, "diverged").ok());
  ASSERT_TRUE(store_->Flush().ok());
  SweepProgress p = Progress();
  EXPECT_EQ(p.failed, 1);
  EXPECT_EQ(p.pending, 2);
  EXPECT_EQ(p.episodes_stored, 0);  // the failed attempt's rows are gone
  EXPECT_EQ(store_->JobDone("nope", 1, 1).code(), Status::Code::kNotFound);
  EXPECT_EQ(store_->JobAssigned("nope", 1, "w").code(), Status::Code::kNotFound);
  EXPECT_EQ(store_->JobRetry("nope", 1, "").code(), Status::Code::kNotFound);
  EXPECT_EQ(store_->JobFailed("nope", 1, "").code(), Status::Code::kNotFound);
  EXPECT_TRUE(store_->Flush().ok());
  EXPECT_EQ(store_->Progress("nope").status().code(), Status::Code::kNotFound);
  EXPECT_EQ(store_->CellResults("nope").status().code(), Status::Code::kNotFound);
}

TEST_F(StoreHotPath, ActivityCountsTheSweepsOwnWorkersAndItsRun) {
  auto a = store_->Activity("s", 15);
  ASSERT_TRUE(a.ok()) << a.status().message();
  EXPECT_EQ(a->live_workers, 0);
  EXPECT_EQ(a->done_this_run, 0);
  ASSERT_TRUE(store_->WorkerSeen({"w1", "h", 1, 1, "0.1.0", 0, "s"}).ok());
  ASSERT_TRUE(store_->WorkerSeen({"w2", "h", 2, 1, "0.1.0", 0, "s"}).ok());
  ASSERT_TRUE(store_->WorkerSeen({"w3", "h", 3, 1, "0.1.0", 0, "another"}).ok());  // not ours
  ASSERT_TRUE(store_->JobAssigned(jobs_[0].id, 1, "w1").ok());
  ASSERT_TRUE(store_->JobDone(jobs_[0].id, 1, 0.1).ok());  // before the claim: another run's
  ASSERT_TRUE(store_->Flush().ok());
  {  // The claim's clock has millisecond resolution: make the job's end clearly earlier.
    RawDb db(path_, /*read_only=*/false);
    db.Exec("UPDATE jobs SET finished_at = '2000-01-01T00:00:00.000Z'");
  }
  ASSERT_TRUE(store_->ClaimSweep("s").ok());
  ASSERT_TRUE(store_->JobAssigned(jobs_[1].id, 1, "w2").ok());
  ASSERT_TRUE(store_->JobDone(jobs_[1].id, 1, 0.1).ok());
  ASSERT_TRUE(store_->Flush().ok());
  a = store_->Activity("s", 15);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->live_workers, 2);
  EXPECT_EQ(a->done_this_run, 1);
  EXPECT_EQ(a->set_aside, 0);
  ASSERT_TRUE(store_->WorkerSetAside("w2", "3 attempts in a row timed out").ok());
  ASSERT_TRUE(store_->WorkerSeen({"w2", "h", 2, 1, "0.1.0", 0, "s"}).ok());  // still aside
  ASSERT_TRUE(store_->WorkerLeft("w1").ok());
  ASSERT_TRUE(store_->Flush().ok());
  a = store_->Activity("s", 15);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->live_workers, 1);
  EXPECT_EQ(a->live_set_aside, 1);
  {  // Age the records: nothing is live any more.
    RawDb db(path_, /*read_only=*/false);
    db.Exec("UPDATE workers SET last_seen = '2000-01-01T00:00:00.000Z'");
  }
  a = store_->Activity("s", 15);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->live_workers, 0);
  EXPECT_EQ(a->live_set_aside, 0);  // only live workers count
  EXPECT_EQ(a->done_this_run, 1);
  EXPECT_EQ(a->run_workers, 1);  // w2 served it last; w1 left
  EXPECT_EQ(a->set_aside, 1);
  EXPECT_EQ(store_->Activity("nope", 15).status().code(), Status::Code::kNotFound);
}

TEST_F(StoreHotPath, SweepWorkersTellQueuedFromStarted) {
  ASSERT_TRUE(store_->WorkerSeen({"w1", "h", 1, 2, "0.1.0", 0, "s"}).ok());
  ASSERT_TRUE(store_->JobAssigned(jobs_[0].id, 1, "w1").ok());
  ASSERT_TRUE(store_->JobAssigned(jobs_[1].id, 1, "w1").ok());
  ASSERT_TRUE(store_->JobAssigned(jobs_[2].id, 1, "w2").ok());  // a worker not recorded
  ASSERT_TRUE(store_->JobStarted(jobs_[0].id).ok());
  ASSERT_TRUE(store_->Flush().ok());
  auto w = store_->SweepWorkers("s", 15);
  ASSERT_TRUE(w.ok()) << w.status().message();
  ASSERT_EQ(w->size(), 2u);
  EXPECT_EQ((*w)[0].id, "w1");
  EXPECT_EQ((*w)[0].slots, 2);
  EXPECT_EQ((*w)[0].held, 2);
  EXPECT_EQ((*w)[0].started, 1);
  EXPECT_TRUE((*w)[0].serving);
  EXPECT_EQ((*w)[1].id, "w2");
  EXPECT_EQ((*w)[1].held, 1);
  EXPECT_FALSE((*w)[1].serving);
  // A retry or a new attempt is not started until its first chunk says so.
  ASSERT_TRUE(store_->JobRetry(jobs_[0].id, 1, "lost").ok());
  ASSERT_TRUE(store_->JobAssigned(jobs_[0].id, 2, "w1").ok());
  ASSERT_TRUE(store_->JobDone(jobs_[1].id, 1, 0.1).ok());
  ASSERT_TRUE(store_->Flush().ok());
  w = store_->SweepWorkers("s", 15);
  ASSERT_TRUE(w.ok());
  EXPECT_EQ((*w)[0].held, 1);
  EXPECT_EQ((*w)[0].started, 0);
  EXPECT_EQ((*w)[0].done, 1);
  EXPECT_EQ(store_->SweepWorkers("nope", 15).status().code(), Status::Code::kNotFound);
}

TEST_F(StoreHotPath, WorkersInsertedThenUpdated) {
  WorkerRecord w{"host-1/42", "host-1", 42, 8, "0.1.0", 0, ""};
  ASSERT_TRUE(store_->WorkerSeen(w).ok());
  ASSERT_TRUE(store_->Flush().ok());
  std::string first;
  {
    RawDb db(path_);
    Rows r = db.Query(
        "SELECT host, pid, slots, version, jobs_done, first_seen, last_seen FROM "
        "workers");
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0][0].text, "host-1");
    EXPECT_EQ(r[0][1].num, 42);
    EXPECT_EQ(r[0][2].num, 8);
    EXPECT_EQ(r[0][3].text, "0.1.0");
    EXPECT_EQ(r[0][4].num, 0);
    first = r[0][5].text;
    EXPECT_FALSE(first.empty());
  }
  w.jobs_done = 17;  // a worker's own count is not taken
  w.slots = 4;
  ASSERT_TRUE(store_->WorkerSeen(w).ok());
  ASSERT_TRUE(store_->WorkerJobsDone(w.id, 12).ok());
  ASSERT_TRUE(store_->WorkerJobsDone(w.id, 8).ok());
  ASSERT_TRUE(store_->WorkerSeen(w).ok());  // seen again: the count stays
  ASSERT_TRUE(store_->Flush().ok());
  RawDb db(path_);
  Rows r = db.Query("SELECT count(*), max(slots), max(jobs_done), max(first_seen) FROM workers");
  EXPECT_EQ(r[0][0].num, 1);
  EXPECT_EQ(r[0][1].num, 4);
  EXPECT_EQ(r[0][2].num, 20);
  EXPECT_EQ(r[0][3].text, first);
}

TEST_F(StoreHotPath, ReadersSeeOnlyCommittedWorkAndMaybeFlushCommitsBigTransactions) {
  auto reader = OpenOrDie(path_, Mode::kReadOnly);
  ASSERT_NE(reader, nullptr);
  const std::string& id = jobs_[0].id;
  ASSERT_TRUE(store_->JobAssigned(id, 1, "w").ok());
  const EpisodeStats e0 = Ep(0, 1.0);
  ASSERT_TRUE(store_->AppendCurve(id, &e0, 1).ok());
  ASSERT_TRUE(store_->MaybeFlush().ok());  // young and small: stays open
  EXPECT_EQ(reader->Progress("s")->episodes_stored, 0);
  EXPECT_EQ(reader->Progress("s")->running, 0);
  // Over 5 000 statements: MaybeFlush commits however young the transaction is.
  std::vector<EpisodeStats> rows;
  for (int e = 1; e <= 5001; ++e) rows.push_back(Ep(e, e));
  for (const auto& r : rows) ASSERT_TRUE(store_->AppendCurve(id, &r, 1).ok());
  ASSERT_TRUE(store_->MaybeFlush().ok());
  EXPECT_EQ(reader->Progress("s")->episodes_stored, 5002);
  EXPECT_EQ(reader->Progress("s")->running, 1);
  // Writes through a read-only store are refused.
  EXPECT_EQ(reader->JobDone(id, 1, 1).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(reader->PutSweep(MakeSweep("x", 1)).code(), Status::Code::kInvalidArgument);
  EXPECT_TRUE(reader->Flush().ok());
}

// ---------------------------------------------------------------- the views

// Mean, sample standard deviation and 95% half-width of `x` by the textbook formulas.
struct Summary {
  double n, mean, sd, ci;
};
Summary Summarize(const std::vector<double>& x) {
  // Two-sided 95% Student t quantiles, from tables: df 1, 2, 3.
  const double t95[] = {0, 12.706204736, 4.302652730, 3.182446305};
  Summary s{static_cast<double>(x.size()), 0, NAN, NAN};
  for (double v : x) s.mean += v;
  s.mean /= s.n;
  if (x.size() > 1) {
    double ss = 0;
    for (double v : x) ss += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(ss / (s.n - 1));
    s.ci = t95[x.size() - 1] * s.sd / std::sqrt(s.n);
  }
  return s;
}

void ExpectNear(const store_test::Cell& c, double want, const std::string& what) {
  if (std::isnan(want)) {
    EXPECT_TRUE(c.null) << what << " = " << c.num << ", want NULL";
  } else {
    EXPECT_FALSE(c.null) << what << " is NULL, want " << want;
    EXPECT_NEAR(c.num, want, 1e-6 * std::max(1.0, std::fabs(want))) << what;
  }
}

void ExpectNear(double got, double want, const std::string& what) {
  if (std::isnan(want)) {
    EXPECT_TRUE(std::isnan(got)) << what << " = " << got << ", want NaN";
  } else {
    EXPECT_NEAR(got, want, 1e-6 * std::max(1.0, std::fabs(want))) << what;
  }
}

// A sweep with hand-chosen returns: cell A (λ = 0) 3 seeds × 4 episodes with test returns
// at episodes 1 and 3 plus a running seed; cell B (λ = 0.5) 4 seeds × 4 episodes without
// tests plus a failed seed; cell C (λ = 0.25) one seed × 25 episodes.
class StoreViews : public ::testing::Test {
 protected:
  const double kA[3][4] = {{1, 2, 3, 4}, {2, 4, 6, 8}, {0, 1, 5, 9}};
  const double kATest[3][4] = {{NAN, 10, NAN, 20}, {NAN, 12, NAN, 26}, {NAN, 11, NAN, 29}};
  const double kB[4][4] = {{-5, -4, -3, -2}, {-1, 0, 1, 2}, {7, 7, 7, 7}, {3, -3, 3, -3}};

  void SetUp() override {
    path_ = dir_.File("v.db");
    store_ = OpenOrDie(path_);
    ASSERT_TRUE(store_->PutSweep(MakeSweep("v", 10)).ok());
    const std::map<std::string, ParamValue> a{{"lambda", 0.0}}, b{{"lambda", 0.5}},
        c{{"lambda", 0.25}};
    std::vector<NewJob> jobs;
    for (int s = 0; s < 4; ++s) jobs.push_back(MakeNewJob(a, s, 4));           // 0..3
    for (int s = 0; s < 5; ++s) jobs.push_back(MakeNewJob(b, s, 4));           // 4..8
    jobs.push_back(MakeNewJob(c, 0, 25, {{"variant", std::string("hole")}}));  // 9
    ASSERT_TRUE(store_->AddSweepJobs("v", jobs).ok());
    ids_.clear();
    for (const auto& j : jobs) ids_.push_back(j.id);
    auto run = [&](int job, const std::vector<EpisodeStats>& curve, const char* end) {
      ASSERT_TRUE(store_->JobAssigned(ids_[job], 1, "w").ok());
      ASSERT_TRUE(store_->AppendCurve(ids_[job], curve.data(), curve.size()).ok());
      if (std::string(end) == "done") {
        ASSERT_TRUE(store_->JobDone(ids_[job], 1, 1.0 + job).ok());
      }
      if (std::string(end) == "failed") {
        ASSERT_TRUE(store_->JobFailed(ids_[job], 3, "x").ok());
      }
    };
    for (int s = 0; s < 3; ++s) {
      std::vector<EpisodeStats> curve;
      for (int e = 0; e < 4; ++e) curve.push_back(Ep(e, kA[s][e], kATest[s][e], 10 * s + e));
      run(s, curve, "done");
    }
    run(3, {Ep(0, 1000), Ep(1, 1000, 1000)}, "running");
    for (int s = 0; s < 4; ++s) {
      std::vector<EpisodeStats> curve;
      for (int e = 0; e < 4; ++e) curve.push_back(Ep(e, kB[s][e]));
      run(4 + s, curve, "done");
    }
    run(8, {Ep(0, -1000)}, "failed");
    std::vector<EpisodeStats> curve;
    for (int e = 0; e < 25; ++e) curve.push_back(Ep(e, e, NAN, 100 + e));
    run(9, curve, "done");
    ASSERT_TRUE(store_->Flush().ok());
  }

  TempDir dir_;
  std::string path_;
  std::unique_ptr<ResultsStore> store_;
  std::vector<std::string> ids_;
};

TEST_F(StoreViews, CurveStatsMatchHandComputedStatistics) {
  RawDb db(path_);
  Rows rows = db.Query(
      "SELECT cell, episode, n, mean, stddev, ci95, n_test, mean_test, ci95_test, lambda, "
      "lambda_action, variant, max_steps, state_rule, C FROM curve_stats WHERE sweep = 'v' "
      "ORDER BY lambda, episode");
  ASSERT_EQ(rows.size(), 4u + 25u + 4u);  // A, C, B by λ
  for (int e = 0; e < 4; ++e) {
    const auto& r = rows[e];
    const std::string at = "A episode " + std::to_string(e);
    EXPECT_EQ(r[0].text, "{\"lambda\":0.0}");
    EXPECT_EQ(r[1].num, e);
    const Summary s = Summarize({kA[0][e], kA[1][e], kA[2][e]});
    EXPECT_EQ(r[2].num, 3) << at;
    ExpectNear(r[3], s.mean, at + " mean");
    ExpectNear(r[4], s.sd, at + " stddev");
    ExpectNear(r[5], s.ci, at + " ci95");
    if (e % 2) {
      const Summary t = Summarize({kATest[0][e], kATest[1][e], kATest[2][e]});
      EXPECT_EQ(r[6].num, 3) << at;
      ExpectNear(r[7], t.mean, at + " mean_test");
      ExpectNear(r[8], t.ci, at + " ci95_test");
    } else {
      EXPECT_EQ(r[6].num, 0) << at;
      EXPECT_TRUE(r[7].null && r[8].null) << at;
    }
    EXPECT_EQ(r[9].num, 0.0);
    EXPECT_EQ(r[10].num, 0.0);
    EXPECT_EQ(r[11].text, "plain");
    EXPECT_EQ(r[12].num, 500);
    EXPECT_EQ(r[13].text, "global");
    EXPECT_EQ(r[14].num, 1.0);
  }
  for (int e = 0; e < 25; ++e) {  // one seed: no spread
    const auto& r = rows[4 + e];
    EXPECT_EQ(r[2].num, 1);
    EXPECT_EQ(r[3].num, e);
    EXPECT_TRUE(r[4].null && r[5].null) << "C episode " << e;
    EXPECT_EQ(r[11].text, "hole");
  }
  for (int e = 0; e < 4; ++e) {
    const auto& r = rows[29 + e];
    const std::string at = "B episode " + std::to_string(e);
    const Summary s = Summarize({kB[0][e], kB[1][e], kB[2][e], kB[3][e]});
    EXPECT_EQ(r[2].num, 4) << at;  // the failed seed is left out
    ExpectNear(r[3], s.mean, at + " mean");
    ExpectNear(r[4], s.sd, at + " stddev");
    ExpectNear(r[5], s.ci, at + " ci95");
    EXPECT_EQ(r[6].num, 0) << at;
  }
}

TEST_F(StoreViews, JobFinalUsesTheLastTwentyEpisodes) {
  RawDb db(path_);
  auto job = [&](int i) {
    Rows r = db.Query(
        "SELECT seed, episodes, final_mean, final_test, n_states, n_actions, state, "
        "cpu_seconds FROM job_final WHERE job_id = '" +
        ids_[i] + "'");
    EXPECT_EQ(r.size(), 1u);
    return r.empty() ? std::vector<store_test::Cell>(8) : r[0];
  };
  auto a2 = job(2);
  EXPECT_EQ(a2[0].num, 2);
  EXPECT_EQ(a2[1].num, 4);
  ExpectNear(a2[2], (0 + 1 + 5 + 9) / 4.0, "A2 final_mean");
  ExpectNear(a2[3], 29, "A2 final_test");
  EXPECT_EQ(a2[4].num, 23);
  EXPECT_EQ(a2[5].num, 46);
  EXPECT_EQ(a2[6].text, "done");
  EXPECT_EQ(a2[7].num, 3.0);
  auto c = job(9);
  ExpectNear(c[2], 14.5, "C final_mean");  // mean of episodes 5..24
  EXPECT_TRUE(c[3].null);
  EXPECT_EQ(c[4].num, 124);
  auto running = job(3);
  EXPECT_EQ(running[6].text, "running");
  ExpectNear(running[3], 1000, "running final_test");
  auto b0 = job(4);
  EXPECT_TRUE(b0[3].null);
  EXPECT_EQ(db.One("SELECT count(*) FROM job_final").num, 10);
}

TEST_F(StoreViews, CellFinalAndCellResultsMatchHandComputedStatistics) {
  // Final performance per job: the mean of all 4 episodes (fewer than 20).
  std::vector<double> fa, fa_test, fb;
  for (int s = 0; s < 3; ++s) {
    fa.push_back((kA[s][0] + kA[s][1] + kA[s][2] + kA[s][3]) / 4);
    fa_test.push_back(kATest[s][3]);
  }
  for (int s = 0; s < 4; ++s) fb.push_back((kB[s][0] + kB[s][1] + kB[s][2] + kB[s][3]) / 4);
  const Summary a = Summarize(fa), at = Summarize(fa_test), b = Summarize(fb);

  RawDb db(path_);
  Rows rows = db.Query(
      "SELECT cell, seeds_done, mean, stddev, ci95, n_test, mean_test, ci95_test, lambda, variant "
      "FROM cell_final WHERE sweep = 'v' ORDER BY first_position");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0][0].text, "{\"lambda\":0.0}");
  EXPECT_EQ(rows[0][1].num, 3);
  ExpectNear(rows[0][2], a.mean, "A mean");
  ExpectNear(rows[0][3], a.sd, "A stddev");
  ExpectNear(rows[0][4], a.ci, "A ci95");
  EXPECT_EQ(rows[0][5].num, 3);
  ExpectNear(rows[0][6], at.mean, "A mean_test");
  ExpectNear(rows[0][7], at.ci, "A ci95_test");
  EXPECT_EQ(rows[1][0].text, "{\"lambda\":0.5}");
  EXPECT_EQ(rows[1][1].num, 4);
  ExpectNear(rows[1][2], b.mean, "B mean");
  ExpectNear(rows[1][3], b.sd, "B stddev");
  ExpectNear(rows[1][4], b.ci, "B ci95");
  EXPECT_EQ(rows[1][5].num, 0);
  EXPECT_TRUE(rows[1][6].null && rows[1][7].null);
  EXPECT_EQ(rows[2][1].num, 1);
  ExpectNear(rows[2][2], 14.5, "C mean");
  EXPECT_TRUE(rows[2][3].null && rows[2][4].null);
  EXPECT_EQ(rows[2][9].text, "hole");

  auto cells = store_->CellResults("v");
  ASSERT_TRUE(cells.ok()) << cells.status().message();
  ASSERT_EQ(cells->size(), 3u);
  const CellResult& ca = (*cells)[0];
  EXPECT_EQ(ca.cell, (std::map<std::string, ParamValue>{{"lambda", 0.0}}));
  EXPECT_EQ(ca.seeds_done, 3);
  // Exactly the view's numbers.
  EXPECT_EQ(ca.mean, rows[0][2].num);
  EXPECT_EQ(ca.stddev, rows[0][3].num);
  EXPECT_EQ(ca.ci95, rows[0][4].num);
  EXPECT_EQ(ca.mean_test, rows[0][6].num);
  EXPECT_EQ(ca.ci95_test, rows[0][7].num);
  const CellResult& cb = (*cells)[1];
  EXPECT_EQ(cb.seeds_done, 4);
  EXPECT_EQ(cb.mean, rows[1][2].num);
  EXPECT_EQ(cb.ci95, rows[1][4].num);
  EXPECT_TRUE(std::isnan(cb.mean_test));
  const CellResult& cc = (*cells)[2];
  EXPECT_EQ(cc.seeds_done, 1);
  EXPECT_EQ(cc.mean, 14.5);
  EXPECT_EQ(cc.stddev, 0.0);
  EXPECT_EQ(cc.ci95, 0.0);

  // Another window: the last 2 episodes of each job.
  auto w2 = store_->CellResults("v", 2);
  ASSERT_TRUE(w2.ok()) << w2.status().message();
  ASSERT_EQ(w2->size(), 3u);
  std::vector<double> fa2, fb2;
  for (int s = 0; s < 3; ++s) fa2.push_back((kA[s][2] + kA[s][3]) / 2);
  for (int s = 0; s < 4; ++s) fb2.push_back((kB[s][2] + kB[s][3]) / 2);
  const Summary a2 = Summarize(fa2), b2 = Summarize(fb2);
  ExpectNear((*w2)[0].mean, a2.mean, "A w2 mean");
  ExpectNear((*w2)[0].stddev, a2.sd, "A w2 stddev");
  ExpectNear((*w2)[0].ci95, a2.ci, "A w2 ci95");
  ExpectNear((*w2)[0].mean_test, at.mean, "A w2 mean_test");
  ExpectNear((*w2)[1].mean, b2.mean, "B w2 mean");
  ExpectNear((*w2)[1].ci95, b2.ci, "B w2 ci95");
  ExpectNear((*w2)[2].mean, 23.5, "C w2 mean");
  // A window of 20 through the parameterised query equals the view.
  auto w20 = store_->CellResults("v", 21);
  ASSERT_TRUE(w20.ok());
  ExpectNear((*w20)[2].mean, 14.0, "C w21 mean");  // episodes 4..24
  EXPECT_EQ(store_->CellResults("v", 0).status().code(), Status::Code::kInvalidArgument);
}

TEST_F(StoreViews, CellResultsListCellsWithoutDoneJobs) {
  ASSERT_TRUE(store_->PutSweep(MakeSweep("empty", 1)).ok());
  ASSERT_TRUE(store_->AddSweepJobs("empty", {MakeNewJob({{"lambda", 0.75}}, 0, 4)}).ok());
  auto cells = store_->CellResults("empty");
  ASSERT_TRUE(cells.ok());
  ASSERT_EQ(cells->size(), 1u);
  EXPECT_EQ((*cells)[0].seeds_done, 0);
  EXPECT_TRUE(std::isnan((*cells)[0].mean));
  EXPECT_TRUE(std::isnan((*cells)[0].mean_test));
}

TEST_F(StoreViews, ExportGivesDoneJobsInMembershipThenEpisodeOrder) {
  std::vector<ExportRow> rows;
  Status st = store_->ExportCurves("v", [&](const ExportRow& r) {
    rows.push_back(r);
    return Status::Ok();
  });
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_EQ(rows.size(), 3u * 4 + 4u * 4 + 25u);
  const int done_jobs[] = {0, 1, 2, 4, 5, 6, 7, 9};
  size_t k = 0;
  for (int j : done_jobs) {
    const int n = j == 9 ? 25 : 4;
    for (int e = 0; e < n; ++e, ++k) {
      ASSERT_EQ(rows[k].job_id, ids_[j]) << k;
      EXPECT_EQ(rows[k].stats.episode, e);
    }
  }
  EXPECT_EQ(rows[5].seed, 1u);
  EXPECT_EQ(rows[5].stats.train_return, kA[1][1]);
  EXPECT_EQ(rows[5].stats.test_return, kATest[1][1]);
  EXPECT_TRUE(std::isnan(rows[4].stats.test_return));
  EXPECT_EQ(rows[5].cell, (std::map<std::string, ParamValue>{{"lambda", 0.0}}));
  EXPECT_EQ(rows.back().cell, (std::map<std::string, ParamValue>{{"lambda", 0.25}}));
  EXPECT_EQ(rows.back().stats.n_states, 124);
  // The callback's error stops the export.
  int calls = 0;
  st = store_->ExportCurves("v", [&](const ExportRow&) {
    return ++calls == 5 ? Status::IoError("disk full") : Status::Ok();
  });
  EXPECT_EQ(st.message(), "disk full");
  EXPECT_EQ(calls, 5);
}

TEST(StoreT95, TableHoldsStudentQuantiles) {
  TempDir dir;
  const std::string path = dir.File("t.db");
  { ASSERT_NE(OpenOrDie(path), nullptr); }
  RawDb db(path);
  const std::pair<int, double> known[] = {{1, 12.7062},  {2, 4.3027},   {3, 3.1824},
                                          {10, 2.2281},  {30, 2.0423},  {31, 2.0395},
                                          {100, 1.9840}, {1000, 1.9623}};
  for (const auto& [df, t] : known) {
    const auto c = db.One("SELECT t FROM t95 WHERE df = " + std::to_string(df));
    EXPECT_NEAR(c.num, t, 1e-3) << "df " << df;
    EXPECT_NEAR(stats::StudentT95(df), t, 1e-3) << "df " << df;
  }
  // Monotone decreasing towards z.
  EXPECT_EQ(db.One("SELECT count(*) FROM t95 AS a JOIN t95 AS b ON b.df = a.df + 1 "
                   "WHERE b.t >= a.t")
                .num,
            0);
  EXPECT_GT(db.One("SELECT min(t) FROM t95").num, stats::kZ975);
}

// ---------------------------------------------------------------- foreign files

void ExpectRefused(const std::string& path, const std::string& want_message) {
  for (const Mode mode : {Mode::kReadWrite, Mode::kReadOnly}) {
    const std::string before = ReadBytes(path);
    auto s = ResultsStore::Open(path, mode);
    ASSERT_FALSE(s.ok()) << path;
    EXPECT_EQ(s.status().code(), Status::Code::kCorruption) << s.status().message();
    EXPECT_EQ(s.status().message(), want_message);
    EXPECT_EQ(ReadBytes(path), before) << "file changed by a refused open";
    EXPECT_FALSE(std::filesystem::exists(path + "-wal"));
  }
}

TEST(StoreForeignFiles, TextFileIsRefusedUntouched) {
  TempDir dir;
  const std::string path = dir.File("notes.txt");
  std::string text;
  for (int i = 0; i < 100; ++i) text += "line " + std::to_string(i) + ": not a database\n";
  WriteBytes(path, text);
  ExpectRefused(path, path + ": file is not a database");
  const std::string tiny = dir.File("tiny.txt");
  WriteBytes(tiny, "hello\n");
  ExpectRefused(tiny, tiny + ": file is not a database");
}

TEST(StoreForeignFiles, RandomBytesAreRefusedUntouched) {
  TempDir dir;
  const std::string path = dir.File("random.bin");
  std::mt19937_64 rng(42);
  std::string bytes(64 * 1024, '\0');
  for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
  WriteBytes(path, bytes);
  ExpectRefused(path, path + ": file is not a database");
}

TEST(StoreForeignFiles, SomeoneElsesSqliteDbIsRefusedUntouched) {
  TempDir dir;
  const std::string path = dir.File("other.db");
  {
    RawDb raw(path, /*read_only=*/false);
    raw.Exec("CREATE TABLE foo(x); INSERT INTO foo VALUES (1), (2);");
  }
  ExpectRefused(path, path + ": not a dpwsweep results DB");
}

TEST(StoreForeignFiles, ForeignWalDbKeepsItsUncheckpointedWal) {
  TempDir dir;
  const std::string path = dir.File("other-wal.db");
  {
    RawDb raw(path, /*read_only=*/false);
    raw.Exec("PRAGMA journal_mode = WAL; PRAGMA wal_autocheckpoint = 0;");
    int off = -1;
    ASSERT_EQ(sqlite3_db_config(raw.get(), SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, &off), SQLITE_OK);
    raw.Exec("CREATE TABLE foo(x); INSERT INTO foo VALUES (1), (2);");
  }
  ASSERT_TRUE(std::filesystem::exists(path + "-wal"));
  const std::string wal = ReadBytes(path + "-wal");
  ASSERT_FALSE(wal.empty());
  for (const Mode mode : {Mode::kReadWrite, Mode::kReadOnly}) {
    const std::string before = ReadBytes(path);
    auto s = ResultsStore::Open(path, mode);
    EXPECT_EQ(s.status().code(), Status::Code::kCorruption);
    EXPECT_EQ(s.status().message(), path + ": not a dpwsweep results DB");
    EXPECT_EQ(ReadBytes(path), before);
    EXPECT_EQ(ReadBytes(path + "-wal"), wal);  // not checkpointed into the file
  }
}

TEST(StoreForeignFiles, NewerSchemaIsRefusedUntouched) {
  TempDir dir;
  const std::string path = dir.File("newer.db");
  {
    RawDb raw(path, /*read_only=*/false);
    raw.Exec("PRAGMA application_id = " + std::to_string(kOurAppId) +
             "; PRAGMA user_version = 99; CREATE TABLE sweeps(name TEXT PRIMARY KEY);");
  }
  ExpectRefused(path, path + ": schema version 99 is newer than this build's (" +
                          std::to_string(kStoreSchemaVersion) + "); upgrade dpwsweep");
}

TEST(StoreForeignFiles, ReadOnlyNeedsAnExistingResultsDb) {
  TempDir dir;
  const std::string missing = dir.File("missing.db");
  auto s = ResultsStore::Open(missing, Mode::kReadOnly);
  EXPECT_EQ(s.status().code(), Status::Code::kNotFound);
  EXPECT_NE(s.status().message().find(missing), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(missing));
  const std::string empty = dir.File("empty.db");
  WriteBytes(empty, "");
  EXPECT_EQ(ResultsStore::Open(empty, Mode::kReadOnly).status().code(), Status::Code::kCorruption);
  EXPECT_EQ(ReadBytes(empty), "");
  // A read-only open of a results DB changes none of its bytes.
  const std::string path = dir.File("r.db");
  {
    auto w = OpenOrDie(path);
    ASSERT_TRUE(w->PutSweep(MakeSweep("a", 1)).ok());
  }
  const std::string before = ReadBytes(path);
  {
    auto r = OpenOrDie(path, Mode::kReadOnly);
    ASSERT_NE(r, nullptr);
    EXPECT_TRUE(r->ListSweeps().ok());
    EXPECT_TRUE(r->Progress("a").ok());
  }
  EXPECT_EQ(ReadBytes(path), before);
}

TEST(StoreForeignFiles, MissingDirectoryIsAnError) {
  TempDir dir;
  auto s = ResultsStore::Open(dir.File("no/such/dir/r.db"), Mode::kReadWrite);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), Status::Code::kIoError);
  EXPECT_NE(s.status().message().find("no/such/dir/r.db"), std::string::npos);
}

}  // namespace
}  // namespace dpw
