// A job resumed from a checkpoint, in fresh objects, gives the uninterrupted run's curve
// bit for bit (docs/checkpoints.md), whatever episode the checkpoint was taken at.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "envs/treasure_hunt/treasure_hunt.h"
#include "tests/worker/checkpoint_util.h"
#include "worker/job/episode_loop.h"

namespace dpw {
namespace {

using testing::Resume;
using testing::RoomJob;
using testing::RunResult;
using testing::RunWith;
using testing::SameRow;
using testing::Straight;
using testing::TreasureJob;

// Checks that stopping `job` at each K and resuming gives the straight run.
void ExpectResumesBitIdentical(const Job& job, const std::vector<int64_t>& ks) {
  const RunResult full = Straight(job);
  ASSERT_EQ(full.rows.size(), static_cast<size_t>(job.episodes));
  for (int64_t k : ks) {
    SCOPED_TRACE("checkpoint at episode " + std::to_string(k));
    const RunResult first = RunWith(job, {}, k);
    ASSERT_EQ(first.rows.size(), static_cast<size_t>(k));
    ASSERT_EQ(first.records.size(), 1u);  // the final checkpoint at the stop
    ASSERT_EQ(first.record_episodes[0], k);
    EXPECT_EQ(first.summary.episodes, k);
    const RunResult rest = Resume(job, first.records[0]);
    ASSERT_EQ(rest.rows.size(), static_cast<size_t>(job.episodes - k));
    std::vector<EpisodeStats> joined = first.rows;
    joined.insert(joined.end(), rest.rows.begin(), rest.rows.end());
    for (size_t i = 0; i < full.rows.size(); ++i)
      ASSERT_TRUE(SameRow(joined[i], full.rows[i])) << "episode " << i;
    EXPECT_EQ(rest.summary.digest, full.summary.digest);
    EXPECT_EQ(rest.summary.digest, DigestOf(full.rows));
    EXPECT_EQ(rest.summary.episodes, job.episodes);
    EXPECT_EQ(rest.summary.first_episode, k);
    EXPECT_EQ(rest.summary.total_steps, full.summary.total_steps);
    EXPECT_EQ(rest.summary.final_mean, full.summary.final_mean);
    EXPECT_EQ(rest.summary.n_states, full.summary.n_states);
    EXPECT_EQ(rest.summary.n_actions, full.summary.n_actions);
  }
}

TEST(CheckpointResume, TreasureHuntEveryVariantLambdaAndInit) {
  const int64_t e = 60;
  for (const char* variant : {"plain", "noise", "hole", "hole_noise"}) {
    for (double lambda : {0.0, 0.5}) {
      for (int64_t init : {int64_t{1}, int64_t{5}}) {
        SCOPED_TRACE(std::string(variant) + " lambda " + std::to_string(lambda) + " init " +
                     std::to_string(init));
        ExpectResumesBitIdentical(TreasureJob(variant, lambda, init, 11, e, /*eval_every=*/7),
                                  {0, 1, e / 2, e - 1});
      }
    }
  }
}

TEST(CheckpointResume, PerPairRuleLambdaActionAndGridSizedStateSet) {
  // Many states (the grid index, not the linear scan) and action widening apart from λ.
  auto job = MakeJob(TreasureHuntSchema(),
                     {{"lambda", 0.7},
                      {"lambda_action", 0.3},
                      {"init", int64_t{5}},
                      {"variant", std::string("noise")},
                      {"state_rule", std::string("per_pair")},
                      {"eval_every", int64_t{25}}},
                     4, 150);
  ASSERT_TRUE(job.ok()) << job.status().message();
  const RunResult full = Straight(*job);
  ASSERT_GT(full.summary.n_states, 64);
  ExpectResumesBitIdentical(*job, {37, 149});
}

TEST(CheckpointResume, ChainOfResumes) {
  // Stop at 10, resume and stop at 25, resume to the end: still the straight curve.
  const Job job = TreasureJob("hole_noise", 0.5, 5, 2, 40, 5);
  const RunResult full = Straight(job);
  const RunResult a = RunWith(job, {}, 10);
  ASSERT_EQ(a.records.size(), 1u);
  auto ca = DecodeCheckpoint(a.records[0], job);
  ASSERT_TRUE(ca.ok()) << ca.status().message();
  RunJobOptions opt;
  opt.resume = &*ca;
  const RunResult b = RunWith(job, opt, 25);
  ASSERT_EQ(b.rows.size(), 15u);
  ASSERT_EQ(b.records.size(), 1u);
  EXPECT_EQ(b.summary.episodes, 25);
  const RunResult c = Resume(job, b.records[0]);
  std::vector<EpisodeStats> joined = a.rows;
  joined.insert(joined.end(), b.rows.begin(), b.rows.end());
  joined.insert(joined.end(), c.rows.begin(), c.rows.end());
  ASSERT_EQ(joined.size(), full.rows.size());
  for (size_t i = 0; i < joined.size(); ++i) EXPECT_TRUE(SameRow(joined[i], full.rows[i])) << i;
  EXPECT_EQ(c.summary.digest, full.summary.digest);
}

TEST(CheckpointResume, PeriodicCheckpointsEachResumeBitIdentical) {
  const Job job = TreasureJob("noise", 0.5, 1, 9, 30, 4);
  RunJobOptions opt;
  opt.policy.every_episodes = 7;
  opt.policy.every_seconds = 0;
  const RunResult run = RunWith(job, opt);
  const RunResult full = Straight(job);
  ASSERT_EQ(run.rows.size(), 30u);
  for (size_t i = 0; i < run.rows.size(); ++i) ASSERT_TRUE(SameRow(run.rows[i], full.rows[i]));
  EXPECT_EQ(run.summary.digest, full.summary.digest);  // checkpoints change nothing
  EXPECT_EQ(run.record_episodes, (std::vector<int64_t>{7, 14, 21, 28}));
  for (size_t r = 0; r < run.records.size(); ++r) {
    const RunResult rest = Resume(job, run.records[r]);
    const size_t k = static_cast<size_t>(run.record_episodes[r]);
    ASSERT_EQ(rest.rows.size(), 30 - k);
    for (size_t i = 0; i < rest.rows.size(); ++i)
      EXPECT_TRUE(SameRow(rest.rows[i], full.rows[k + i]));
    EXPECT_EQ(rest.summary.digest, full.summary.digest);
  }
}

TEST(CheckpointResume, Room3dSmallImage) {
  const int64_t e = 12;
  for (int64_t init : {int64_t{1}, int64_t{5}}) {
    SCOPED_TRACE("init " + std::to_string(init));
    ExpectResumesBitIdentical(RoomJob(0.5, init, 3, e, /*eval_every=*/4), {0, 1, e / 2, e - 1});
  }
  ExpectResumesBitIdentical(RoomJob(0.0, 5, 8, e, 3), {5});
}

TEST(CheckpointResume, PolicyTriggers) {
  const Job job = TreasureJob("plain", 0.5, 1, 5, 12);
  RunJobOptions by_time;  // a period far below an episode: a checkpoint at every boundary
  by_time.policy = {0, 1e-12};
  RunResult r = RunWith(job, by_time);
  EXPECT_EQ(r.record_episodes, (std::vector<int64_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}));
  RunJobOptions off;  // no trigger: none while running, one at a stop
  off.policy = {0, 0.0};
  EXPECT_TRUE(RunWith(job, off).records.empty());
  r = RunWith(job, off, 4);
  EXPECT_EQ(r.record_episodes, std::vector<int64_t>{4});
  off.checkpoint_on_stop = false;
  EXPECT_TRUE(RunWith(job, off, 4).records.empty());
  RunJobOptions both;  // the episode trigger with a long period: every 5
  both.policy = {5, 3600.0};
  EXPECT_EQ(RunWith(job, both).record_episodes, (std::vector<int64_t>{5, 10}));
}

// The learner restored from a checkpoint answers every nearest-neighbour query as the
// original does, ties (equidistant states) to the lowest index included.
TEST(CheckpointResume, RestoredLearnerAnswersNearestLikeTheOriginal) {
  using Learner = DpwLearner<2, 1>;
  LearnerParams p;
  p.init = 5;
  p.lambda = 0.5;
  const Box<2> obs{{0, 0}, {15, 15}};
  const Box<1> act{{0}, {6.28}};
  Learner original(p, obs, act, Rng(7));
  // A lattice of states: many exact ties for queries at cell centres and edges, and
  // enough points for the grid index (with a rebuild or two).
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) original.AddState({0.5 * i, 0.5 * j});
  LearnerState saved;
  original.SaveTo(&saved);
  Learner restored(p, obs, act, Rng(7));
  ASSERT_TRUE(restored.RestoreFrom(saved).ok());
  ASSERT_EQ(restored.num_states(), original.num_states());
  Rng q(99);
  int ties = 0;
  for (int t = 0; t < 20000; ++t) {
    Vec<2> o;
    if (t % 2 == 0) {  // lattice midpoints: 2 or 4 equidistant states
      o = {0.25 * static_cast<double>(q.UniformIndex(60)),
           0.25 * static_cast<double>(q.UniformIndex(60))};
    } else {
      o = {q.Uniform(-1, 16), q.Uniform(-1, 16)};
    }
    const uint32_t a = original.NearestState(o), b = restored.NearestState(o);
    ASSERT_EQ(a, b) << o[0] << "," << o[1];
    // The answer is the lowest index among the equidistant nearest states.
    double best = 1e300;
    uint32_t lowest = 0;
    int equal = 0;
    for (uint32_t s = 0; s < original.num_states(); ++s) {
      const double d = SquaredDistance<2>(original.state(s), o);
      if (d < best)
        best = d, lowest = s, equal = 1;
      else if (d == best)
        ++equal;
    }
    ASSERT_EQ(a, lowest);
    ties += equal > 1;
  }
  EXPECT_GT(ties, 1000);
  // A learner of another seed refuses the record (its init states and A0 differ).
  Learner other(p, obs, act, Rng(8));
  EXPECT_EQ(other.RestoreFrom(saved).code(), Status::Code::kCorruption);
}

}  // namespace
}  // namespace dpw
