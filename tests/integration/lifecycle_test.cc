// The sweep lifecycle and status through the real commands: list, show, note, tag and
// delete on a DB of two sweeps sharing jobs; unknown commands and bare usage; status
// --watch and --format json against a running sweep; sweep -q's outcome line.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/integration/sweep_fixture.h"

namespace dpw::testing {
namespace {

using std::chrono::seconds;

std::string Spec(const std::string& name, int seeds, int episodes, const std::string& lambdas) {
  return "name = \"" + name + "\"\ntask = \"treasure_hunt\"\nseeds = " + std::to_string(seeds) +
         "\nepisodes = " + std::to_string(episodes) + "\ndescription = \"sweep " + name +
         "\"\n[grid]\nlambda = [" + lambdas + "]\n";
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// Returns the first column of every row of `sql` on the DB at `path`, as text.
std::vector<std::string> Column(const std::string& path, const std::string& sql) {
  std::vector<std::string> out;
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sql;
  while (s && sqlite3_step(s) == SQLITE_ROW) {
    const unsigned char* t = sqlite3_column_text(s, 0);
    out.push_back(t ? reinterpret_cast<const char*>(t) : "NULL");
  }
  sqlite3_finalize(s);
  sqlite3_close_v2(db);
  return out;
}

class LifecycleTest : public SweepFixture {};

TEST_F(LifecycleTest, ListShowNoteTagAndDeleteKeepTheOtherSweep) {
  // "a" and "b" share their λ 0.5 jobs.
  const std::string a = WriteSpec(Spec("a", 3, 40, "0.0, 0.5"), "a.toml");
  const std::string b = WriteSpec(Spec("b", 3, 40, "0.5, 0.75"), "b.toml");
  auto ra = RunCoordinator({"sweep", a, "--local-workers", "2"});
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  auto rb = RunCoordinator({"sweep", b, "--local-workers", "2"});
  ASSERT_EQ(rb.exit_code, 0) << rb.err;

  ASSERT_EQ(RunCoordinator({"note", "b", "keep this one"}).exit_code, 0);
  auto tag = RunCoordinator({"tag", "b", "paper", "fig1"});
  ASSERT_EQ(tag.exit_code, 0) << tag.err;
  EXPECT_EQ(tag.out, "b: fig1 paper\n");
  ASSERT_EQ(RunCoordinator({"tag", "a", "scratch"}).exit_code, 0);
  EXPECT_EQ(RunCoordinator({"tag", "a", "two words"}).exit_code, 2);

  auto list = RunCoordinator({"list"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  const auto rows = Lines(list.out);
  ASSERT_EQ(rows.size(), 3u) << list.out;
  EXPECT_EQ(rows[0].rfind("name", 0), 0u);
  EXPECT_EQ(rows[1].rfind("a ", 0), 0u) << rows[1];
  EXPECT_NE(rows[1].find("done"), std::string::npos);
  EXPECT_NE(rows[1].find("6/0/6"), std::string::npos) << rows[1];
  EXPECT_NE(rows[1].find("scratch"), std::string::npos);
  EXPECT_NE(rows[2].find("fig1,paper"), std::string::npos) << rows[2];
  EXPECT_NE(rows[2].find("sweep b — note: keep this one"), std::string::npos) << rows[2];
  auto json = RunCoordinator({"list", "--format", "json", "--tag", "paper"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  auto j = nlohmann::json::parse(json.out);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["name"], "b");
  EXPECT_EQ(j[0]["total"], 6);
  EXPECT_EQ(j[0]["note"], "keep this one");
  auto csv = RunCoordinator({"list", "--format", "csv"});
  EXPECT_EQ(csv.out.rfind("name,task,state,done,failed,", 0), 0u) << csv.out;

  auto show = RunCoordinator({"show", "b"});
  ASSERT_EQ(show.exit_code, 0) << show.err;
  for (const char* want :
       {"sweep b (treasure_hunt): done", "note: keep this one", "tags: fig1 paper",
        "grid: lambda = [0.5, 0.75]", "6 done", "seeds: 3 (0..2); episodes: 40",
        "spec (as stored):", "workers that ran its jobs:"})
    EXPECT_NE(show.out.find(want), std::string::npos) << want << "\n" << show.out;
  EXPECT_EQ(RunCoordinator({"show", "nope"}).exit_code, 2);

  // Without a terminal and without --yes, nothing is deleted.
  auto refused = RunCoordinator({"delete", "a"});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("--yes"), std::string::npos) << refused.err;
  auto del = RunCoordinator({"delete", "a", "--yes"});
  ASSERT_EQ(del.exit_code, 0) << del.err;
  EXPECT_EQ(del.out,
            "deleted sweep a: 3 jobs, 120 curve rows; 3 jobs shared with other sweeps are kept\n");
  ExpectCompleteAndIdentical(b);  // b's jobs, the shared ones included, are all there
  list = RunCoordinator({"list"});
  EXPECT_EQ(Lines(list.out).size(), 2u) << list.out;
  EXPECT_EQ(RunCoordinator({"delete", "a", "--yes"}).exit_code, 2);  // no such sweep
  // The deleted sweep runs again from scratch, its shared jobs reused.
  auto again = RunCoordinator({"sweep", a, "--local-workers", "2"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("6 of 6 jobs done (3 this run)"), std::string::npos) << again.out;
  ExpectCompleteAndIdentical(a);
}

TEST_F(LifecycleTest, UnknownCommandsGetASuggestionAndBareCommandsTheUsage) {
  auto r = RunCoordinator({"result"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("error: unknown command 'result' — did you mean 'results'?\n", 0), 0u)
      << r.err;
  for (const char* c : {"  list ", "  show ", "  delete ", "  note ", "  tag ", "  status "})
    EXPECT_NE(r.err.find(c), std::string::npos) << c << "\n" << r.err;
  auto bare = RunProcess({DPW_COORDINATOR_BIN}, Env());
  EXPECT_EQ(bare.exit_code, 2);
  EXPECT_NE(bare.err.find("Usage: dpw-coordinator"), std::string::npos) << bare.err;
  EXPECT_NE(bare.err.find("list"), std::string::npos);
  auto worker = RunProcess({DPW_WORKER_BIN, "run-on"}, Env());
  EXPECT_EQ(worker.exit_code, 2);
  EXPECT_EQ(worker.err.rfind("error: unknown command 'run-on' — did you mean 'run-one'?\n", 0), 0u)
      << worker.err;
  auto help = RunProcess({DPW_WORKER_BIN, "run-one", "--help"}, Env());
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("default: 100 (room3d), 500 (treasure_hunt)"), std::string::npos)
      << help.out;
  auto render = RunProcess({DPW_WORKER_BIN, "render", "--help"}, Env());
  EXPECT_EQ(render.exit_code, 0);
  EXPECT_NE(render.out.find("task: room3d"), std::string::npos) << render.out;
  EXPECT_EQ(render.out.find("treasure_hunt"), std::string::npos) << render.out;
}

TEST_F(LifecycleTest, StatusWatchFollowsARunningSweepAndExitsWhenItEnds) {
  // λ = 0 jobs run every episode to the step cap (~1 s each): the sweep outlasts the
  // checks below on a fast idle machine too.
  const std::string spec =
      WriteSpec(Spec("watched", 10, 6000, "0.0, 0.5") + "[params]\nmax_steps = 10000\n");
  auto c = Coordinator({"sweep", spec, "--local-workers", "2"});
  ASSERT_TRUE(c->WaitForStderr("jobs done: 2", seconds(60)));
  // The store commits within 100 ms of a job's end: read until a done job is seen.
  nlohmann::json during;
  const auto deadline = std::chrono::steady_clock::now() + seconds(30);
  do {
    auto once = RunCoordinator({"status", "--format", "json"});
    ASSERT_EQ(once.exit_code, 0) << once.err;
    during = nlohmann::json::parse(once.out);
  } while (during["run"]["done"].get<int>() < 2 && std::chrono::steady_clock::now() < deadline);
  const std::string once = during.dump();
  EXPECT_EQ(during["state"], "running");
  EXPECT_EQ(during["running_now"], true);
  EXPECT_GE(during["run"]["done"].get<int>(), 2);
  EXPECT_TRUE(during["eta_s"].is_number()) << once;
  EXPECT_EQ(during["live_workers"], 2) << once;
  EXPECT_GE(during["jobs"]["running"].get<int>(), 1) << once;
  EXPECT_LE(during["jobs"]["running"].get<int>(), 2) << once;  // one slot per worker

  // A running sweep is not deleted, --yes or not.
  auto del = RunCoordinator({"delete", "watched", "--yes"});
  EXPECT_EQ(del.exit_code, 1);
  EXPECT_NE(del.err.find("is running"), std::string::npos) << del.err;

  auto watch = Coordinator({"status", "--watch", "--format", "json"});
  auto ran = c->Wait(seconds(120));
  ASSERT_EQ(ran.exit_code, 0) << ran.err;
  auto w = watch->Wait(seconds(10));  // it stops by itself within a second or so
  ASSERT_FALSE(w.timed_out);
  EXPECT_EQ(w.exit_code, 0) << w.err;
  const auto lines = Lines(w.out);
  ASSERT_GE(lines.size(), 1u);
  auto last = nlohmann::json::parse(lines.back());
  EXPECT_EQ(last["state"], "done");
  EXPECT_TRUE(last["eta_s"].is_null());
  EXPECT_EQ(last["live_workers"], 0);
  EXPECT_EQ(last["jobs"]["done"], 20);
  for (size_t i = 0; i + 1 < lines.size(); ++i)  // every earlier report: still running
    EXPECT_EQ(nlohmann::json::parse(lines[i])["running_now"], true) << lines[i];

  auto after = RunCoordinator({"status"});
  ASSERT_EQ(after.exit_code, 0);
  EXPECT_NE(after.out.find("last run: 20 job(s) done"), std::string::npos) << after.out;
  EXPECT_EQ(after.out.find("ETA"), std::string::npos) << after.out;
  EXPECT_NE(after.out.find("0 running, 0 queued on workers"), std::string::npos) << after.out;
  // Every job counted once for the worker that did it.
  auto sum = RunCoordinator({"show", "watched"});
  int64_t done = 0;
  bool in_workers = false;
  for (const auto& l : Lines(sum.out)) {
    if (l == "  workers that ran its jobs:") in_workers = true;
    if (l == "  spec (as stored):") in_workers = false;
    const auto at = l.rfind(": ");
    if (in_workers && l.rfind("    ", 0) == 0 && at != std::string::npos)
      done += std::stoll(l.substr(at + 2));  // "    ID on HOST: N done"
  }
  EXPECT_EQ(done, 20) << sum.out;
  // workers.jobs_done agrees with the jobs table, worker by worker.
  EXPECT_EQ(Column(db_,
                   "SELECT count(*) FROM workers AS w WHERE w.jobs_done IS NOT (SELECT count(*) "
                   "FROM jobs AS j WHERE j.worker = w.id AND j.state = 'done')"),
            std::vector<std::string>{"0"});
  EXPECT_EQ(Column(db_, "SELECT SUM(jobs_done) FROM workers"), std::vector<std::string>{"20"});
  // Both workers served it (its last run).
  EXPECT_EQ(Column(db_, "SELECT count(*) FROM workers WHERE sweep = 'watched'"),
            std::vector<std::string>{"2"});
}

TEST_F(LifecycleTest, QuietSweepPrintsOnlyItsOutcome) {
  const std::string spec = WriteSpec(Spec("quiet", 2, 20, "0.0"));
  auto r = RunCoordinator({"sweep", spec, "--local-workers", "1", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 1u) << r.out;
  EXPECT_EQ(lines[0].rfind("sweep quiet: 2 of 2 jobs done (2 this run) in ", 0), 0u) << r.out;
  EXPECT_NE(lines[0].find("results in " + db_), std::string::npos) << r.out;
}

}  // namespace
}  // namespace dpw::testing
