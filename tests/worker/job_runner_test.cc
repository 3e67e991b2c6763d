// Determinism (docs/design.md §6) and the paper's qualitative behaviour on Treasure Hunt.
#include "worker/job/job_runner.h"

#include <gtest/gtest.h>

#include <cstring>
#include <thread>
#include <vector>

#include "envs/treasure_hunt/treasure_hunt.h"

namespace dpw {
namespace {

Job TreasureJob(double lambda, int64_t init, int64_t seed, int64_t episodes,
                const std::string& variant = "plain") {
  auto job = MakeJob(TreasureHuntSchema(),
                     {{"lambda", lambda}, {"init", init}, {"variant", variant}}, seed, episodes);
  EXPECT_TRUE(job.ok()) << job.status().message();
  return *job;
}

std::vector<EpisodeStats> Curve(const Job& job, JobSummary* summary = nullptr) {
  std::vector<EpisodeStats> rows;
  auto s = RunJob(job, [&](const EpisodeStats& e) { rows.push_back(e); });
  EXPECT_TRUE(s.ok());
  if (summary) *summary = *s;
  return rows;
}

bool BitIdentical(const std::vector<EpisodeStats>& a, const std::vector<EpisodeStats>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].episode != b[i].episode || a[i].steps != b[i].steps ||
        a[i].n_states != b[i].n_states || a[i].n_actions != b[i].n_actions ||
        std::memcmp(&a[i].train_return, &b[i].train_return, sizeof(double)) != 0)
      return false;
  }
  return true;
}

TEST(JobRunner, SameJobTwiceIsBitIdentical) {
  for (const char* v : {"plain", "noise", "hole", "hole_noise"}) {
    const Job job = TreasureJob(0.5, 5, 3, 200, v);
    JobSummary s1, s2;
    const auto a = Curve(job, &s1);
    const auto b = Curve(job, &s2);
    ASSERT_EQ(a.size(), 200u);
    EXPECT_TRUE(BitIdentical(a, b)) << v;
    EXPECT_EQ(s1.digest, s2.digest);
    EXPECT_EQ(s1.digest, DigestOf(a));
  }
}

TEST(JobRunner, AnotherSeedGivesAnotherCurve) {
  const auto a = Curve(TreasureJob(0.5, 1, 1, 100, "noise"));
  const auto b = Curve(TreasureJob(0.5, 1, 2, 100, "noise"));
  EXPECT_FALSE(BitIdentical(a, b));
}

TEST(JobRunner, NothingButTheJobChangesTheCurve) {
  // Concurrent threads, interleaved other jobs and a different order give the same curve.
  const Job job = TreasureJob(1.0 / 3.0, 5, 11, 150, "hole_noise");
  const auto want = Curve(job);
  std::vector<std::vector<EpisodeStats>> got(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      Curve(TreasureJob(0.25, 1, 100 + t, 50 * t + 1, "noise"));  // unrelated work first
      got[t] = Curve(job);
    });
  }
  for (auto& th : threads) th.join();
  for (const auto& g : got) EXPECT_TRUE(BitIdentical(g, want));
}

TEST(JobRunner, SummaryMatchesRows) {
  JobSummary s;
  const auto rows = Curve(TreasureJob(0.5, 1, 4, 60), &s);
  int64_t steps = 0;
  for (const auto& r : rows) steps += r.steps;
  double last = 0;
  for (size_t i = 40; i < 60; ++i) last += rows[i].train_return;
  EXPECT_EQ(s.episodes, 60);
  EXPECT_EQ(s.total_steps, steps);
  EXPECT_DOUBLE_EQ(s.final_mean, last / 20);
  EXPECT_EQ(s.n_states, rows.back().n_states);
  EXPECT_EQ(s.n_actions, rows.back().n_actions);
}

TEST(JobRunner, RowsAreConsistent) {
  const auto rows = Curve(TreasureJob(0.5, 5, 8, 100, "hole"));
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].episode, static_cast<int64_t>(i));
    EXPECT_GE(rows[i].steps, 1);
    EXPECT_LE(rows[i].steps, 500);
    EXPECT_GE(rows[i].n_states, 5);
    EXPECT_GE(rows[i].n_actions, 25);
    EXPECT_FALSE(rows[i].has_test());
    if (i > 0) {
      EXPECT_GE(rows[i].n_states, rows[i - 1].n_states);
    }
  }
}

double FinalMean(double lambda, int64_t init, int64_t seed) {
  JobSummary s;
  Curve(TreasureJob(lambda, init, seed, 300), &s);
  return s.final_mean;
}

TEST(JobRunner, DpwBeatsFixedGridOnPlain) {
  // 24 fixed seeds, 300 episodes: λ = 0.5 (init 1) ends far above λ = 0 (init 1).
  double dpw = 0, fixed = 0;
  const int seeds = 24;
  for (int seed = 0; seed < seeds; ++seed) {
    dpw += FinalMean(0.5, 1, seed);
    fixed += FinalMean(0.0, 1, seed);
  }
  dpw /= seeds;
  fixed /= seeds;
  EXPECT_GT(dpw, 900.0);
  EXPECT_GT(dpw - fixed, 500.0) << "λ=0.5: " << dpw << "  λ=0: " << fixed;
}

TEST(JobRunner, EvaluationPointsCarryTestReturns) {
  auto job = MakeJob(TreasureHuntSchema(),
                     {{"lambda", 0.5}, {"eval_every", int64_t{25}}, {"eval_episodes", int64_t{3}}},
                     1, 100);
  ASSERT_TRUE(job.ok());
  const auto rows = Curve(*job);
  int with_test = 0;
  for (const auto& r : rows) with_test += r.has_test();
  EXPECT_EQ(with_test, 4);
  EXPECT_TRUE(rows[24].has_test());
  EXPECT_TRUE(std::isfinite(rows[99].test_return));
}

TEST(JobRunner, UnknownTaskIsAnError) {
  Job job = TreasureJob(0.5, 1, 1, 1);
  job.task = "chess";
  auto s = RunJob(job, [](const EpisodeStats&) {});
  EXPECT_FALSE(s.ok());
}

}  // namespace
}  // namespace dpw
