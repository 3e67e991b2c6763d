// The test-only task chain end to end: run-one and a local sweep through test-only
// dpw-worker and dpw-coordinator builds that link it (real processes, real DDS on
// loopback, a real SQLite file), into a DB a regular build wrote first.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "envs/task_registry.h"
#include "tests/integration/sweep_fixture.h"
#include "worker/job/job_runner.h"

namespace dpw::testing {
namespace {

using std::chrono::seconds;

class ChainSweepTest : public SweepFixture {
 protected:
  void SetUp() override {
    SweepFixture::SetUp();
    // The coordinator's local workers: the test-only worker (local_workers.cc).
    setenv("DPW_WORKER", DPW_WORKER_BIN, 1);
  }
};

TEST_F(ChainSweepTest, RunOnePrintsTheCurveOfTheInProcessRun) {
  auto r =
      ChildProcess({DPW_WORKER_BIN, "run-one", "--task", "chain", "--chain-length", "3",
                    "--goal-reward", "5", "--seed", "2", "--episodes", "30", "--eval-every", "10"},
                   Env())
          .Wait(seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream out(r.out);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(out, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 31u) << r.out;
  EXPECT_EQ(lines[0], "episode,train_return,test_return,steps,n_states,n_actions");
  auto job =
      MakeJob(*FindTask("chain"),
              {{"chain_length", 3.0}, {"goal_reward", 5.0}, {"eval_every", int64_t{10}}}, 2, 30);
  ASSERT_TRUE(job.ok()) << job.status().message();
  std::vector<EpisodeStats> want;
  auto s = RunJob(*job, [&](const EpisodeStats& e) { want.push_back(e); });
  ASSERT_TRUE(s.ok());
  for (size_t i = 0; i < want.size(); ++i) {
    const EpisodeStats& e = want[i];
    // run-one's rows: shortest round-trip reals, the test return only where evaluated.
    std::ostringstream row;
    row << e.episode << ',';
    EXPECT_EQ(lines[i + 1].rfind(row.str(), 0), 0u) << lines[i + 1];
    EXPECT_EQ(lines[i + 1].find(",,") != std::string::npos, !e.has_test()) << lines[i + 1];
  }
  char digest[17];
  std::snprintf(digest, sizeof digest, "%016llx", static_cast<unsigned long long>(s->digest));
  EXPECT_NE(r.err.find("run-one: chain seed 2: 30 episodes"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(std::string("digest ") + digest), std::string::npos) << r.err;
}

TEST_F(ChainSweepTest, LocalSweepCompletesIdenticalWithItsParametersAsViewColumns) {
  // First a regular build's sweep: its DB's views know no chain parameter.
  const std::string plain = WriteSpec(
      "name = \"plain\"\ntask = \"treasure_hunt\"\nseeds = 2\nepisodes = 20\n"
      "[grid]\nlambda = [0.0, 0.5]\n",
      "plain.toml");
  auto p = ChildProcess({DPW_PLAIN_COORDINATOR_BIN, "sweep", plain, "--local-workers", "2", "--db",
                         db_, "--domain", std::to_string(domain_)},
                        {{"CYCLONEDDS_URI", Env().at("CYCLONEDDS_URI")}, {"DPW_WORKER", ""}})
               .Wait(seconds(180));
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_EQ(QueryInt(db_,
                     "SELECT count(*) FROM pragma_table_info('cell_final') WHERE name = "
                     "'chain_length'"),
            0);
  const int64_t plain_rows =
      QueryInt(db_, "SELECT count(*) FROM curve WHERE task = 'treasure_hunt'");
  EXPECT_EQ(plain_rows, 4 * 20);

  const std::string spec = WriteSpec(
      "name = \"chain\"\ntask = \"chain\"\nseeds = 2\nepisodes = 40\n"
      "[params]\ngoal_reward = 5.0\neval_every = 10\neval_episodes = 2\n"
      "[grid]\nchain_length = [2.0, 4.0]\nlambda = [0.25, 0.5]\n");
  auto r = RunCoordinator({"sweep", spec, "--local-workers", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("8 of 8 jobs done (8 this run)"), std::string::npos) << r.out;
  // Every curve bit-identical to the in-process run; the earlier sweep's too.
  ExpectCompleteAndIdentical(spec);
  ExpectCompleteAndIdentical(plain);
  EXPECT_EQ(QueryInt(db_, "SELECT count(*) FROM curve WHERE task = 'treasure_hunt'"), plain_rows);
  // Its parameters are view columns, with the cells' values; NULL for other tasks.
  for (const char* view : {"curve", "curve_stats", "job_final", "cell_final"})
    for (const char* col : {"chain_length", "goal_reward"})
      EXPECT_EQ(QueryInt(db_, std::string("SELECT count(*) FROM pragma_table_info('") + view +
                                  "') WHERE name = '" + col + "'"),
                1)
          << view << "." << col;
  EXPECT_EQ(QueryInt(db_, "SELECT count(*) FROM cell_final WHERE sweep = 'chain'"), 4);
  EXPECT_EQ(QueryInt(db_,
                     "SELECT count(DISTINCT chain_length) FROM cell_final WHERE sweep = "
                     "'chain' AND seeds_done = 2 AND chain_length IN (2.0, 4.0)"),
            2);
  EXPECT_EQ(QueryInt(db_,
                     "SELECT count(*) FROM job_final WHERE task = 'chain' AND goal_reward = "
                     "5.0 AND state = 'done'"),
            8);
  EXPECT_EQ(QueryInt(db_,
                     "SELECT count(*) FROM curve_stats WHERE sweep = 'chain' AND n = 2 AND "
                     "chain_length = 4.0"),
            2 * 40);
  EXPECT_EQ(QueryInt(db_,
                     "SELECT count(*) FROM curve WHERE task = 'treasure_hunt' AND "
                     "chain_length IS NOT NULL"),
            0);
  // The chain's rewards: the end reached (goal_reward 5) in some episode of every cell.
  EXPECT_EQ(QueryInt(db_,
                     "SELECT count(DISTINCT chain_length || '/' || lambda) FROM curve WHERE "
                     "task = 'chain' AND train_return = 5.0"),
            4);
}

}  // namespace
}  // namespace dpw::testing
