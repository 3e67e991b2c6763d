// Sweeps that grow (more seeds, a new grid value, edits that define no job), are refused
// when they would change jobs, and failed jobs retried: real coordinator and worker
// processes, loopback DDS, a real SQLite file.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>

#include <chrono>
#include <string>
#include <vector>

#include "coordinator/spec/sweep_spec.h"
#include "envs/task_registry.h"
#include "tests/integration/sweep_fixture.h"

namespace dpw::testing {
namespace {

using std::chrono::seconds;

std::string Spec(const std::string& seeds, const std::string& lambdas, int episodes = 40,
                 const std::string& extra = "") {
  return "name = \"g\"\ntask = \"treasure_hunt\"\nseeds = " + seeds +
         "\nepisodes = " + std::to_string(episodes) + "\n" + extra + "[grid]\nlambda = [" +
         lambdas + "]\n";
}

// Returns the rows of `sql` on `db` (read-only), each row's columns joined with '|'.
std::vector<std::string> Rows(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  std::vector<std::string> out;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(h, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sqlite3_errmsg(h);
  while (st && sqlite3_step(st) == SQLITE_ROW) {
    std::string row;
    for (int c = 0; c < sqlite3_column_count(st); ++c) {
      const unsigned char* t = sqlite3_column_text(st, c);
      row += (c ? "|" : "") + std::string(t ? reinterpret_cast<const char*>(t) : "NULL");
    }
    out.push_back(row);
  }
  sqlite3_finalize(st);
  sqlite3_close(h);
  return out;
}

class GrowRetryTest : public SweepFixture {
 protected:
  // What a refused spec must leave unchanged: the sweep row, memberships, job states.
  std::vector<std::string> Snapshot() {
    std::vector<std::string> s = Rows(db_, "SELECT name, spec, n_jobs, state FROM sweeps");
    for (const auto& r : Rows(db_,
                              "SELECT sweep, job_id, position, cell FROM sweep_jobs ORDER BY "
                              "sweep, position"))
      s.push_back(r);
    for (const auto& r : Rows(db_, "SELECT id, state, attempts FROM jobs ORDER BY id"))
      s.push_back(r);
    return s;
  }
  // Runs sweep "g" of two jobs with one worker, stopped while it runs the second job
  // (λ = 0.5, a few seconds; λ = 0 is quick): that job fails after 1 s without progress
  // (max_attempts = 1). Returns the spec's path.
  std::string FailTheSecondJob() {
    const std::string spec =
        WriteSpec(Spec("1", "0.0, 0.5", 40000, "max_attempts = 1\njob_timeout = 1\n"), "a.toml");
    auto parsed = LoadSweepSpec(spec, FindTask, TaskNames());
    EXPECT_TRUE(parsed.ok());
    auto jobs = ExpandSweep(*parsed, FindTask);
    EXPECT_TRUE(jobs.ok() && jobs->size() == 2u);
    const std::string second = (*jobs)[1].id;
    auto w = Worker(service_);
    // A checkpoint every 0.1 s: its log line says the second job runs.
    auto c = Coordinator({"sweep", spec, "--local-workers", "0", "--service", service_,
                          "--checkpoint-every", "0.1"});
    EXPECT_TRUE(
        c->WaitForStderr("job " + second + " attempt 1: checkpoint at episode", seconds(60)))
        << "the second job did not start";
    w->Signal(SIGSTOP);
    auto r = c->Wait(seconds(60));
    w->Signal(SIGKILL);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("error: 1 job(s) failed:\n  lambda=0.5 seed=0: no progress for 1 s (job "
                         "timeout) (job " +
                         second.substr(0, 8) +
                         "…, 1 attempt)\nrerun them with: dpw-coordinator resume --db " + db_ +
                         " --sweep g --retry-failed\n"),
              std::string::npos)
        << r.err;
    return spec;
  }
};

TEST_F(GrowRetryTest, MoreSeedsAndANewGridValueRunOnlyTheNewJobs) {
  const std::string first = WriteSpec(Spec("2", "0.0, 0.5"), "a.toml");
  auto r = RunCoordinator({"sweep", first, "--local-workers", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("4 of 4 jobs done (4 this run)"), std::string::npos) << r.out;

  const std::string seeds = WriteSpec(Spec("3", "0.0, 0.5"), "b.toml");
  r = RunCoordinator({"sweep", seeds, "--local-workers", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("6 of 6 jobs done (2 this run)"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("sweep g grows by 2 job(s): seed 2 added"), std::string::npos) << r.err;

  const std::string grid = WriteSpec(Spec("3", "0.0, 0.5, 0.25"), "c.toml");
  r = RunCoordinator({"sweep", grid, "--local-workers", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("9 of 9 jobs done (3 this run)"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("grid.lambda: 0.25 added"), std::string::npos) << r.err;
  ExpectCompleteAndIdentical(grid);
  // The stored spec is the latest; the new members come after the old ones.
  EXPECT_EQ(Rows(db_, "SELECT n_jobs FROM sweeps WHERE name = 'g'"), std::vector<std::string>{"9"});
  const auto positions = Rows(db_,
                              "SELECT j.seed, j.lambda FROM sweep_jobs s JOIN jobs j ON "
                              "j.id = s.job_id WHERE s.sweep = 'g' ORDER BY s.position");
  ASSERT_EQ(positions.size(), 9u);
  EXPECT_EQ(positions[4], "2|0.0");
  EXPECT_EQ(positions[6], "0|0.25");
  // results covers every cell.
  auto res = RunCoordinator({"results", "--sweep", "g", "--format", "csv"});
  ASSERT_EQ(res.exit_code, 0) << res.err;
  EXPECT_NE(res.out.find("0.25"), std::string::npos) << res.out;
}

TEST_F(GrowRetryTest, ASampledSweepGrowsByMoreSamplesKeepingItsPoints) {
  const auto sampled = [](int samples) {
    return Spec("2", "0.0, 0.5", 40, "") + "[sample]\nsamples = " + std::to_string(samples) +
           "\nalpha = { loguniform = [0.05, 0.5] }\n";
  };
  const std::string first = WriteSpec(sampled(4), "a.toml");
  auto r = RunCoordinator({"sweep", first, "--local-workers", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("16 of 16 jobs done (16 this run)"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("4 distinct sample point(s) of 4 drawn (sobol)"), std::string::npos)
      << r.err;
  const std::string more = WriteSpec(sampled(6), "b.toml");
  r = RunCoordinator({"sweep", more, "--local-workers", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("24 of 24 jobs done (8 this run)"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("sweep g grows by 8 job(s): sample.samples 4 → 6"), std::string::npos)
      << r.err;
  ExpectCompleteAndIdentical(more);
  // Each sampled point is a cell of the results: 2 λ × 6 α.
  EXPECT_EQ(Rows(db_, "SELECT COUNT(DISTINCT cell) FROM sweep_jobs WHERE sweep = 'g'"),
            std::vector<std::string>{"12"});
  auto res = RunCoordinator({"results", "--sweep", "g", "--format", "csv"});
  ASSERT_EQ(res.exit_code, 0) << res.err;
  EXPECT_NE(res.out.find("alpha"), std::string::npos) << res.out;
  // A wider range moves every point: refused.
  const std::string wider =
      WriteSpec(sampled(6).replace(sampled(6).find("0.05, 0.5"), 9, "0.05, 0.6"), "c.toml");
  r = RunCoordinator({"sweep", wider, "--local-workers", "1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("would change 24 of its jobs: sample.alpha loguniform [0.05, 0.5] → "
                       "loguniform [0.05, 0.6]"),
            std::string::npos)
      << r.err;
}

TEST_F(GrowRetryTest, AChangedEpisodeCountIsRefusedWithTheDifferenceAndNothingChanges) {
  const std::string first = WriteSpec(Spec("2", "0.0, 0.5"), "a.toml");
  ASSERT_EQ(RunCoordinator({"sweep", first, "--local-workers", "1"}).exit_code, 0);
  const auto before = Snapshot();
  const std::string longer = WriteSpec(Spec("2", "0.0, 0.5", 50), "b.toml");
  auto r = RunCoordinator({"sweep", longer, "--local-workers", "1"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("error: sweep g already exists and this spec would change 4 of its jobs: "
                       "episodes 40 → 50; use a new sweep name (done jobs with the same "
                       "parameters are reused)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(Snapshot(), before);
  const std::string fewer = WriteSpec(Spec("1", "0.0"), "c.toml");
  r = RunCoordinator({"sweep", fewer, "--local-workers", "1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("would drop 3 jobs: seed 1 removed; grid.lambda: 0.5 removed"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(Snapshot(), before);
}

TEST_F(GrowRetryTest, ACommentOrDescriptionEditIsAccepted) {
  const std::string first = WriteSpec(Spec("2", "0.0, 0.5"), "a.toml");
  ASSERT_EQ(RunCoordinator({"sweep", first, "--local-workers", "1"}).exit_code, 0);
  const std::string edited =
      WriteSpec("# the same sweep, described\n" +
                    Spec("2", "0.0,   0.5", 40, "description = \"now with words\"\n"),
                "b.toml");
  auto r = RunCoordinator({"sweep", edited, "--local-workers", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("4 of 4 jobs done (0 this run)"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("spec updated (description changed); no new jobs"), std::string::npos)
      << r.err;
  const auto spec = Rows(db_, "SELECT spec FROM sweeps WHERE name = 'g'");
  ASSERT_EQ(spec.size(), 1u);
  EXPECT_NE(spec[0].find("now with words"), std::string::npos);
}

TEST_F(GrowRetryTest, AFailedJobIsRetriedByResumeAndItsFailureKept) {
  const std::string spec = FailTheSecondJob();
  ASSERT_FALSE(HasFailure());
  // Without --retry-failed nothing runs again.
  auto again = RunCoordinator({"resume", "--sweep", "g", "--local-workers", "0"});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.out.find("1 of 2 jobs done (0 this run)"), std::string::npos) << again.out;
  // With it the job runs once more and completes; its failure stays on record.
  auto r = RunCoordinator({"resume", "--sweep", "g", "--local-workers", "1", "--retry-failed"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("1 failed job(s) get fresh attempts"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("2 of 2 jobs done (1 this run)"), std::string::npos) << r.out;
  ExpectCompleteAndIdentical(spec);
  const auto history = Rows(db_,
                            "SELECT a.attempt, a.error, a.worker IS NOT NULL FROM "
                            "attempt_failures a JOIN jobs j ON j.key = a.job WHERE j.lambda = 0.5");
  EXPECT_EQ(history, std::vector<std::string>{"1|no progress for 1 s (job timeout)|1"});
  EXPECT_EQ(Rows(db_, "SELECT attempts, failures, state FROM jobs WHERE lambda = 0.5"),
            std::vector<std::string>{"2|0|done"});
}

TEST_F(GrowRetryTest, ANewSweepNameReusesTheFailedJobAndSweepRetryFailedRunsIt) {
  FailTheSecondJob();
  ASSERT_FALSE(HasFailure());
  // The same jobs under another name with a sane timeout: the failed job is failed there
  // too until --retry-failed.
  const std::string other = WriteSpec(
      "name = \"g2\"\ntask = \"treasure_hunt\"\nseeds = 1\nepisodes = 40000\n"
      "job_timeout = 60\n[grid]\nlambda = [0.0, 0.5]\n",
      "b.toml");
  auto r = RunCoordinator({"sweep", other, "--local-workers", "1"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("1 of 2 jobs done (0 this run)"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("  lambda=0.5 seed=0: no progress for 1 s (job timeout)"), std::string::npos)
      << r.err;
  r = RunCoordinator({"sweep", other, "--local-workers", "1", "--retry-failed"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 of 2 jobs done (1 this run)"), std::string::npos) << r.out;
  ExpectCompleteAndIdentical(other);
  EXPECT_EQ(Rows(db_, "SELECT COUNT(*) FROM attempt_failures"), std::vector<std::string>{"1"});
}

}  // namespace
}  // namespace dpw::testing
