// The sweep service end to end: real coordinator and worker processes, real DDS on
// loopback, a real SQLite file.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "envs/task_registry.h"
#include "tests/integration/sweep_fixture.h"

namespace dpw::testing {
namespace {

using std::chrono::seconds;

std::string Spec(const std::string& name, int seeds, int episodes, const std::string& extra = "") {
  return "name = \"" + name + "\"\ntask = \"treasure_hunt\"\nseeds = " + std::to_string(seeds) +
         "\nepisodes = " + std::to_string(episodes) + "\n" + extra +
         "\n[grid]\nlambda = [0.0, 0.25, 0.5]\ninit = [1, 5]\n";
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

class SweepTest : public SweepFixture {};

// Every parameter of a treasure_hunt job, comma-separated in the task schema's order.
std::string TreasureHuntParams() {
  std::string s;
  for (const auto& d : JobParamDefs(*FindTask("treasure_hunt")))
    s += (s.empty() ? "" : ",") + d.name;
  return s;
}

TEST_F(SweepTest, TwoLocalWorkersCompleteIdenticalToRunOneAndRerunDoesNothing) {
  const std::string spec = WriteSpec(Spec("two", 4, 120, "[params]\nvariant = \"hole_noise\"\n"
                                                         "eval_every = 40\neval_episodes = 2\n"));
  auto r = RunCoordinator({"sweep", spec, "--local-workers", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("24 of 24 jobs done (24 this run)"), std::string::npos) << r.out;
  // The fixture's CYCLONEDDS_URI opens the sweep: it runs without DDS Security, and says so.
  EXPECT_NE(r.err.find("DDS Security is off"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("results in " + db_), std::string::npos);
  // The summary's job CPU is the jobs' recorded CPU time (3 significant digits, with its
  // unit: "68.8 ms", "1.23 s").
  const size_t cpu_at = r.out.find(" of job CPU");
  ASSERT_NE(cpu_at, std::string::npos) << r.out;
  const size_t num_at = r.out.rfind('(', cpu_at);
  ASSERT_NE(num_at, std::string::npos);
  std::istringstream cpu_text(r.out.substr(num_at + 1, cpu_at - num_at - 1));
  double cpu = 0;
  std::string unit;
  cpu_text >> cpu >> unit;
  ASSERT_TRUE(unit == "s" || unit == "ms" || unit == "µs") << r.out;
  cpu *= unit == "ms" ? 1e-3 : unit == "µs" ? 1e-6 : 1.0;
  EXPECT_NEAR(cpu, JobCpuSeconds("two"), 0.005 * JobCpuSeconds("two") + 1e-6) << r.out;
  ExpectCompleteAndIdentical(spec);
  // The same spec again: everything is done already, nothing runs, nothing changes.
  auto again = RunCoordinator({"sweep", spec, "--local-workers", "2"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("24 of 24 jobs done (0 this run)"), std::string::npos) << again.out;
  ExpectCompleteAndIdentical(spec);
}

TEST_F(SweepTest, Room3dSweepMatchesRunOneWithTestReturns) {
  const std::string spec = WriteSpec(
      "name = \"room\"\ntask = \"room3d\"\nseeds = 2\nepisodes = 8\n"
      "[params]\nwidth = 40\nheight = 30\neval_every = 4\neval_episodes = 2\n"
      "[grid]\nlambda = [0.0, 0.5]\nshaping = [\"on\", \"off\"]\n");
  auto r = RunCoordinator({"sweep", spec, "--local-workers", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("8 of 8 jobs done (8 this run)"), std::string::npos) << r.out;
  // Every curve bit-identical to RunJob's (run-one's code), test returns included.
  ExpectCompleteAndIdentical(spec);
  auto test = RunCoordinator({"export", "--sweep", "room", "--format", "csv"});
  ASSERT_EQ(test.exit_code, 0) << test.err;
  // 8 jobs × 2 evaluation points (after episodes 4 and 8) carry a test_return.
  int with_test = 0;
  std::istringstream lines(test.out);
  std::string line, header;
  std::getline(lines, header);
  const auto cols = std::count(header.begin(), header.end(), ',');
  size_t test_col = 0;
  {
    std::istringstream h(header);
    std::string name;
    for (size_t i = 0; std::getline(h, name, ','); ++i)
      if (name == "test_return") test_col = i;
  }
  ASSERT_GT(test_col, 0u) << header;
  while (std::getline(lines, line)) {
    ASSERT_EQ(std::count(line.begin(), line.end(), ','), cols) << line;
    std::istringstream f(line);
    std::string v;
    for (size_t i = 0; i <= test_col; ++i) std::getline(f, v, ',');
    with_test += !v.empty();
  }
  EXPECT_EQ(with_test, 16);
}

TEST_F(SweepTest, KillNineOneOfThreeWorkersReassignsAndMatches) {
  const std::string spec = WriteSpec(Spec("kill-worker", 10, 3000));
  auto w1 = Worker(service_), w2 = Worker(service_), w3 = Worker(service_);
  auto c = Coordinator({"sweep", spec, "--local-workers", "0", "--service", service_});
  ASSERT_TRUE(c->WaitForStderr("jobs done: 8", seconds(60))) << "sweep did not progress";
  w2->Signal(SIGKILL);
  EXPECT_EQ(w2->Wait(seconds(10)).exit_code, 128 + SIGKILL);
  // Noticed through the lease and its jobs reassigned within 10 s.
  EXPECT_TRUE(c->WaitForStderr(" left (", seconds(10)));
  auto r = c->Wait(seconds(120));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ExpectCompleteAndIdentical(spec);
}

TEST_F(SweepTest, KillNineCoordinatorThenResumeWithTheSameWorkers) {
  const std::string spec = WriteSpec(Spec("kill-coordinator", 10, 3000));
  auto w1 = Worker(service_), w2 = Worker(service_);
  {
    auto c = Coordinator({"sweep", spec, "--local-workers", "0", "--service", service_});
    ASSERT_TRUE(c->WaitForStderr("jobs done: 8", seconds(60)));
    c->Signal(SIGKILL);
    EXPECT_EQ(c->Wait(seconds(10)).exit_code, 128 + SIGKILL);
  }
  auto r = RunCoordinator({"resume", "--sweep", "kill-coordinator", "--local-workers", "0",
                           "--service", service_});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ExpectCompleteAndIdentical(spec);
  // The workers were not restarted: both still serve.
  EXPECT_EQ(kill(w1->pid(), 0), 0);
  EXPECT_EQ(kill(w2->pid(), 0), 0);
  const std::string again = r.err;
  EXPECT_NE(again.find("done by"), std::string::npos);
}

TEST_F(SweepTest, SigintToAWorkerReassignsWithoutAFailure) {
  const std::string spec = WriteSpec(Spec("sigint", 4, 20000));
  auto w1 = Worker(service_), w2 = Worker(service_);
  auto c = Coordinator({"sweep", spec, "--local-workers", "0", "--service", service_});
  ASSERT_TRUE(c->WaitForStderr("jobs done: 2", seconds(60)));
  w1->Signal(SIGINT);
  const auto wr = w1->Wait(seconds(30));
  EXPECT_EQ(wr.exit_code, 0) << wr.err;  // a clean stop
  auto r = c->Wait(seconds(180));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ExpectCompleteAndIdentical(spec);
  EXPECT_EQ(TotalFailures("sigint"), 0);
}

TEST_F(SweepTest, SixteenLocalWorkersAllReceiveWork) {
  const std::string spec = WriteSpec(Spec("sixteen", 40, 2500));
  auto r = RunCoordinator({"sweep", spec, "--local-workers", "16"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(WorkersThatDidJobs("sixteen").size(), 16u);
  ExpectCompleteAndIdentical(spec);
}

TEST_F(SweepTest, SigintToTheCoordinatorStopsCleanlyAndResumeFinishes) {
  const std::string spec = WriteSpec(Spec("stop", 10, 3000));
  auto c = Coordinator({"sweep", spec, "--local-workers", "2"});
  ASSERT_TRUE(c->WaitForStderr("jobs done: 5", seconds(60)));
  c->Signal(SIGINT);
  auto r = c->Wait(seconds(30));
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_NE(r.err.find("resume with: dpw-coordinator resume --db " + db_ + " --sweep stop"),
            std::string::npos) << r.err;
  auto status = RunCoordinator({"status", "--sweep", "stop"});
  EXPECT_EQ(status.exit_code, 0);
  EXPECT_NE(status.out.find("interrupted"), std::string::npos) << status.out;
  EXPECT_NE(status.out.find("0 running"), std::string::npos) << status.out;
  auto resumed = RunCoordinator({"resume", "--local-workers", "2"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  ExpectCompleteAndIdentical(spec);
}

TEST_F(SweepTest, ResultsAndExportCommands) {
  const std::string spec = WriteSpec(Spec("report", 3, 50));
  ASSERT_EQ(RunCoordinator({"sweep", spec, "--local-workers", "2"}).exit_code, 0);
  auto table = RunCoordinator({"results"});
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("seeds"), std::string::npos);
  auto csv = RunCoordinator({"results", "--format", "csv"});
  ASSERT_EQ(csv.exit_code, 0);
  // The sweep, then every parameter in the task schema's order, then the numbers.
  EXPECT_EQ(csv.out.rfind("sweep," + TreasureHuntParams() +
                              ",seeds_done,final_window,final_mean,final_stddev,final_ci95,test_n,"
                              "test_mean,test_stddev,test_ci95\n",
                          0),
            0u)
      << csv.out;
  EXPECT_EQ(std::count(csv.out.begin(), csv.out.end(), '\n'), 7);  // header + 6 cells
  auto json = RunCoordinator({"results", "--format", "json"});
  EXPECT_NE(json.out.find("\"seeds_done\":3"), std::string::npos) << json.out;
  // The table: the varied keys in the spec's order (lambda, then init) and the fixed ones.
  EXPECT_NE(table.out.find("\nlambda  init  seeds  "), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("\nfixed: C=1, alpha=0.15, gamma=0.85,"), std::string::npos)
      << table.out;
  const std::string out = dir_ + "/curves.csv";
  auto ex = RunCoordinator({"export", "--sweep", "report", "--out", out});
  ASSERT_EQ(ex.exit_code, 0) << ex.err;
  const std::string text = Slurp(out);
  EXPECT_EQ(text.rfind("sweep,job_id,seed," + TreasureHuntParams() +
                           ",episode,train_return,test_return,steps,n_states,n_actions\n",
                       0),
            0u)
      << text.substr(0, 300);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 18 * 50);
  auto exj = RunCoordinator({"export", "--sweep", "report", "--format", "json"});
  EXPECT_EQ(exj.exit_code, 0);
  EXPECT_NE(exj.out.find("\"train_return\""), std::string::npos);
}

TEST_F(SweepTest, AnyKeyAnalysisAcrossTwoSweeps) {
  // An α × λ sweep, and a second sweep of α = 0.5 with other seeds.
  const std::string a = WriteSpec(
      "name = \"ab\"\ntask = \"treasure_hunt\"\nseeds = 3\nepisodes = 40\n"
      "[grid]\nalpha = [0.05, 0.5]\nlambda = [0.0, 0.5]\n",
      "a.toml");
  const std::string b = WriteSpec(
      "name = \"other\"\ntask = \"treasure_hunt\"\nseeds = [10, 11, 12]\nepisodes = 40\n"
      "[params]\nalpha = 0.5\n[grid]\nlambda = [0.0, 0.5]\n",
      "b.toml");
  ASSERT_EQ(RunCoordinator({"sweep", a, "--local-workers", "2"}).exit_code, 0);
  ASSERT_EQ(RunCoordinator({"sweep", b, "--local-workers", "2"}).exit_code, 0);

  auto by_alpha = RunCoordinator({"compare", "--sweep", "ab", "--by", "alpha", "--format", "csv"});
  ASSERT_EQ(by_alpha.exit_code, 0) << by_alpha.err;
  EXPECT_EQ(by_alpha.out.rfind("lambda,alpha_a,alpha_b,n_a,n_b,", 0), 0u) << by_alpha.out;
  EXPECT_NE(by_alpha.out.find("\n0,0.05,0.5,3,3,"), std::string::npos) << by_alpha.out;
  EXPECT_NE(by_alpha.out.find("\n0.5,0.05,0.5,3,3,"), std::string::npos) << by_alpha.out;
  EXPECT_EQ(std::count(by_alpha.out.begin(), by_alpha.out.end(), '\n'), 3);

  auto no_lambda = RunCoordinator({"compare", "--sweep", "other", "--by", "gamma"});
  EXPECT_EQ(no_lambda.exit_code, 2);
  EXPECT_NE(no_lambda.err.find("gamma does not vary in sweep other; compare by one of: lambda"),
            std::string::npos)
      << no_lambda.err;

  auto by_sweep = RunCoordinator(
      {"compare", "--sweep", "ab", "--sweep", "other", "--by", "sweep", "--format", "json"});
  ASSERT_EQ(by_sweep.exit_code, 0) << by_sweep.err;
  // Cells of equal parameters: (α 0.5, λ 0) and (α 0.5, λ 0.5); α 0.05 has no partner.
  size_t pairs = 0;
  for (size_t at = by_sweep.out.find("\"verdict\""); at != std::string::npos;
       at = by_sweep.out.find("\"verdict\"", at + 1))
    ++pairs;
  EXPECT_EQ(pairs, 2u) << by_sweep.out;
  EXPECT_NE(by_sweep.out.find("\"sweep_a\":\"ab\""), std::string::npos) << by_sweep.out;
  EXPECT_NE(by_sweep.out.find("\"sweep_b\":\"other\""), std::string::npos);
  EXPECT_NE(by_sweep.out.find("\"alpha\":0.5,\"better_sweep\""), std::string::npos) << by_sweep.out;

  const std::string fig = dir_ + "/alpha.png";
  auto plot = RunCoordinator({"plot", "--sweep", "ab", "--by", "alpha", "--out", fig});
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  const std::string gp = Slurp(dir_ + "/alpha.gp");
  EXPECT_NE(gp.find("title 'alpha = 0.05'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set title 'lambda = 0.5'"), std::string::npos) << gp;
  EXPECT_GT(std::filesystem::file_size(fig), 1000u);

  auto results =
      RunCoordinator({"results", "--sweep", "ab", "--sweep", "other", "--format", "csv"});
  ASSERT_EQ(results.exit_code, 0) << results.err;
  EXPECT_EQ(std::count(results.out.begin(), results.out.end(), '\n'), 1 + 4 + 2);
  EXPECT_NE(results.out.find("\nother,1,0.5,"), std::string::npos) << results.out;
  auto ex = RunCoordinator({"export", "--sweep", "ab", "--sweep", "other"});
  ASSERT_EQ(ex.exit_code, 0) << ex.err;
  EXPECT_EQ(std::count(ex.out.begin(), ex.out.end(), '\n'), 1 + 6 * 3 * 40);
}

TEST_F(SweepTest, BadSpecsAreRejectedBeforeAnythingIsWritten) {
  struct Case {
    std::string toml, names;
  };
  const std::vector<Case> cases = {
      {"name = \"x\"\ntask = \"treasure_hunt\"\nseeds = 2\nepisodes = [", "TOML syntax error"},
      {Spec("x", 2, 10, "[params]\ngamma = 1.0\n"), "gamma"},
      {Spec("x", 0, 10), "seeds"},
      {Spec("x", 2, 0), "episodes"},
      {"name = \"x\"\ntask = \"chess\"\nseeds = 2\nepisodes = 5\n", "task"},
      {Spec("x", 2, 10, "sedes = 4\n"), "sedes"},
  };
  for (const auto& c : cases) {
    const std::string spec = WriteSpec(c.toml);
    auto r = RunCoordinator({"sweep", spec, "--local-workers", "1"});
    EXPECT_EQ(r.exit_code, 2) << c.names;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(db_)) << "a DB was written for a bad spec";
  }
}

TEST_F(SweepTest, BadNetworkOptionsAreRejectedBeforeAnythingIsWritten) {
  const std::string spec = WriteSpec(Spec("x", 2, 10));
  struct Case {
    std::vector<std::string> args;
    std::string names;
  };
  const std::vector<Case> cases = {
      {{"--interface", "eth0\"/><x"}, "--interface"},
      {{"--interface", "lo", "--peer", "a b"}, "--peer"},
      {{"--peer", "127.0.0.1"}, "--peer requires --interface"},
      {{"--interface", "lo", "--dds-config", "file:///dev/null"}, "excludes"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = {"sweep", spec, "--local-workers", "0"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    auto r = RunCoordinator(args);
    EXPECT_EQ(r.exit_code, 2) << c.names << ": " << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(db_)) << "a DB was written for bad options";
  }
}

TEST_F(SweepTest, ForeignOrNewerDbIsRefusedAndUntouched) {
  const std::string spec = WriteSpec(Spec("x", 1, 5));
  {
    std::ofstream(db_) << "these are somebody's notes, not a database\n";
  }
  const std::string before = Slurp(db_);
  for (const char* cmd : {"sweep", "status", "results"}) {
    std::vector<std::string> args = {cmd};
    if (std::string(cmd) == "sweep") args.insert(args.end(), {spec, "--local-workers", "1"});
    auto r = RunCoordinator(args);
    EXPECT_NE(r.exit_code, 0) << cmd;
    EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(db_), std::string::npos) << r.err;
  }
  EXPECT_EQ(Slurp(db_), before);
}

}  // namespace
}  // namespace dpw::testing
