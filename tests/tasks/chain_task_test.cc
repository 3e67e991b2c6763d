// The test-only task chain, in process: its files alone register it (schema, dimensions,
// runner); its jobs run, checkpoint and resume; the store's columns take its parameters
// after today's; and a writer recreates views that lack them, touching nothing else.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "common/curve.h"
#include "coordinator/store/schema.h"
#include "envs/task_registry.h"
#include "tests/coordinator/store_test_util.h"
#include "tests/tasks/chain/chain.h"
#include "worker/job/checkpoint.h"
#include "worker/job/job_runner.h"
#include "worker/job/task_runner.h"

namespace dpw {
namespace {

using store_test::Dump;
using store_test::MakeSweep;
using store_test::OpenOrDie;
using store_test::RawDb;
using store_test::TempDir;

Job ChainJob(double length, int64_t seed, int64_t episodes) {
  auto job = MakeJob(
      *FindTask("chain"),
      {{"chain_length", length}, {"lambda", 0.5}, {"eval_every", int64_t{5}}, {"init", int64_t{3}}},
      seed, episodes);
  EXPECT_TRUE(job.ok()) << job.status().message();
  return *job;
}

std::vector<EpisodeStats> Curve(const Job& job, JobSummary* summary = nullptr) {
  std::vector<EpisodeStats> rows;
  auto s = RunJob(job, [&](const EpisodeStats& e) { rows.push_back(e); });
  EXPECT_TRUE(s.ok()) << s.status().message();
  if (summary != nullptr && s.ok()) *summary = *s;
  return rows;
}

TEST(ChainTask, ItsFilesAloneRegisterSchemaDimensionsAndRunner) {
  const auto names = TaskNames();
  EXPECT_EQ(names, (std::vector<std::string>{"chain", "room3d", "treasure_hunt"}));
  const TaskRegistration* reg = FindTaskRegistration("chain");
  ASSERT_NE(reg, nullptr);
  EXPECT_EQ(&reg->schema(), &ChainSchema());
  EXPECT_EQ(reg->obs_dim, 1);
  EXPECT_EQ(reg->act_dim, 1);
  ASSERT_NE(FindTaskRunner("chain"), nullptr);
  EXPECT_EQ(FindTaskRunner("no_such_task"), nullptr);
  // The config is read by the schema's names: a given value lands in its field.
  const Job job = ChainJob(3.5, 0, 1);
  const ChainConfig c = ChainConfig::FromParamSet(job.params);
  EXPECT_EQ(c.chain_length, 3.5);
  EXPECT_EQ(c.goal_reward, ChainConfig{}.goal_reward);
  EXPECT_EQ(c.max_steps, ChainConfig{}.max_steps);
}

TEST(ChainTask, JobsRunDeterministicallyAndReachTheEnd) {
  const Job job = ChainJob(3.0, 7, 60);
  JobSummary a, b;
  const auto rows = Curve(job, &a);
  ASSERT_EQ(rows.size(), 60u);
  EXPECT_EQ(Curve(job, &b).size(), 60u);
  EXPECT_EQ(a.digest, b.digest);
  EXPECT_EQ(a.digest, DigestOf(rows));
  // Some episode reaches the end (goal_reward, terminal before the cap), some test return
  // is recorded (eval_every 5).
  const double goal = ChainConfig{}.goal_reward;
  EXPECT_TRUE(std::any_of(rows.begin(), rows.end(), [&](const EpisodeStats& e) {
    return e.train_return == goal && e.steps < ChainConfig{}.max_steps;
  }));
  EXPECT_TRUE(rows[4].has_test());
  EXPECT_FALSE(rows[3].has_test());
  // Another seed, another curve.
  JobSummary other;
  Curve(ChainJob(3.0, 8, 60), &other);
  EXPECT_NE(other.digest, a.digest);
}

TEST(ChainTask, CheckpointResumesBitForBit) {
  const Job job = ChainJob(4.0, 3, 30);
  JobSummary whole;
  const auto want = Curve(job, &whole);
  std::vector<std::vector<uint8_t>> records;
  RunJobOptions opt;
  opt.policy.every_episodes = 10;
  opt.policy.every_seconds = 0;
  opt.on_checkpoint = [&](std::vector<uint8_t> r, int64_t) { records.push_back(std::move(r)); };
  ASSERT_TRUE(RunJob(
                  job, [](const EpisodeStats&) {}, opt)
                  .ok());
  ASSERT_EQ(records.size(), 2u);
  auto c = DecodeCheckpoint(records[0], job);
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->next_episode, 10);
  EXPECT_EQ(c->loop.learner.obs_dim, 1);
  RunJobOptions resume;
  resume.resume = &*c;
  std::vector<EpisodeStats> rest;
  auto s = RunJob(
      job, [&](const EpisodeStats& e) { rest.push_back(e); }, resume);
  ASSERT_TRUE(s.ok()) << s.status().message();
  ASSERT_EQ(rest.size(), 20u);
  for (size_t i = 0; i < rest.size(); ++i) {
    EXPECT_EQ(rest[i].episode, want[10 + i].episode);
    EXPECT_EQ(std::memcmp(&rest[i].train_return, &want[10 + i].train_return, sizeof(double)), 0);
  }
  EXPECT_EQ(s->digest, whole.digest);
}

TEST(ChainTask, ViewColumnsTakeItsParametersAfterTodays) {
  const auto& tasks = store::TaskParamColumns();
  ASSERT_EQ(tasks.size(), 3u);
  EXPECT_EQ(tasks[0].first, "treasure_hunt");
  EXPECT_EQ(tasks[1].first, "room3d");
  EXPECT_EQ(tasks[2].first, "chain");
  EXPECT_EQ(tasks[2].second,
            (std::vector<std::string>{"chain_length", "goal_reward", "max_steps"}));
  const auto& cols = store::ViewParamColumns();
  ASSERT_GE(cols.size(), 2u);
  // Its own parameters come last; max_steps was there already.
  EXPECT_EQ(cols[cols.size() - 2], "chain_length");
  EXPECT_EQ(cols.back(), "goal_reward");
  EXPECT_EQ(std::count(cols.begin(), cols.end(), "max_steps"), 1);
}

// The columns of view `view` of the DB at `path`.
std::vector<std::string> ViewColumns(const std::string& path, const std::string& view) {
  RawDb db(path);
  std::vector<std::string> out;
  for (const auto& row : db.Query("SELECT name FROM pragma_table_info('" + view + "')"))
    out.push_back(row[0].text);
  return out;
}

bool Has(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

TEST(ChainTask, AWriterRecreatesViewsLackingItsParametersAndNothingElse) {
  TempDir dir;
  const std::string path = dir.File("r.db"), fresh = dir.File("fresh.db");
  {
    auto store = OpenOrDie(path);
    ASSERT_TRUE(store->PutSweep(MakeSweep("s", 1)).ok());
  }
  OpenOrDie(fresh).reset();
  // The views of a build without the chain task: every column but chain's.
  {
    RawDb raw(path, /*read_only=*/false);
    for (const char* v : {"curve", "curve_stats", "job_final", "cell_final"}) {
      const std::string sql =
          raw.One("SELECT sql FROM sqlite_schema WHERE name = '" + std::string(v) + "'").text;
      std::string narrow = sql;
      for (const char* col : {"chain_length", "goal_reward"}) {
        const std::string cut =
            ", json_extract(" +
            std::string(std::strcmp(v, "curve") == 0 || std::strcmp(v, "job_final") == 0 ? "j"
                                                                                         : "r") +
            ".params, '$." + col + "') AS " + col;
        const size_t at = narrow.find(cut);
        ASSERT_NE(at, std::string::npos) << v << " " << col;
        narrow.erase(at, cut.size());
      }
      raw.Exec(std::string("DROP VIEW ") + v + "; " + narrow + ";");
    }
  }
  ASSERT_FALSE(Has(ViewColumns(path, "curve"), "chain_length"));
  const std::string kTables =
      "SELECT type, name, sql FROM sqlite_schema WHERE type != 'view' ORDER BY name";
  std::string tables_before, rows_before;
  {
    RawDb raw(path);
    tables_before = Dump(raw, kTables);
    rows_before = Dump(raw, "SELECT * FROM sweeps") + Dump(raw, "SELECT * FROM t95");
  }
  // A reader leaves the file as it is.
  OpenOrDie(path, ResultsStore::Mode::kReadOnly).reset();
  ASSERT_FALSE(Has(ViewColumns(path, "cell_final"), "goal_reward"));
  // A writer recreates the views: those of a fresh DB, the rest untouched.
  OpenOrDie(path).reset();
  for (const char* v : {"curve", "curve_stats", "job_final", "cell_final"}) {
    EXPECT_TRUE(Has(ViewColumns(path, v), "chain_length")) << v;
    EXPECT_TRUE(Has(ViewColumns(path, v), "goal_reward")) << v;
  }
  RawDb raw(path), want(fresh);
  const std::string kViews =
      "SELECT name, sql FROM sqlite_schema WHERE type = 'view' ORDER BY name";
  EXPECT_EQ(Dump(raw, kViews), Dump(want, kViews));
  EXPECT_EQ(Dump(raw, kTables), tables_before);
  EXPECT_EQ(Dump(raw, "SELECT * FROM sweeps") + Dump(raw, "SELECT * FROM t95"), rows_before);
  EXPECT_EQ(raw.One("PRAGMA user_version").num, kStoreSchemaVersion);
}

}  // namespace
}  // namespace dpw
