// The room3d environment: rewards, shaping, the step cap, evaluation, and whole jobs.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/job.h"
#include "envs/room3d/room3d.h"
#include "envs/task_registry.h"
#include "worker/job/episode_loop.h"
#include "worker/job/job_runner.h"

namespace dpw {
namespace room3d {
namespace {

constexpr double kPi = 3.14159265358979323846;

Room3d MakeEnv(const Room3dConfig& c = Room3dConfig{}) {
  auto env = Room3d::Create(c);
  EXPECT_TRUE(env.ok()) << env.status().message();
  return std::move(env).value();
}

// A start with the robot at (2, 5) and the flag `distance` m away at `bearing` radians
// (positive: to the robot's left), the robot facing +x.
Placement Facing(double distance, double bearing) {
  Placement p;
  p.robot = {2.0, 5.0, 0.0};
  p.flag = {2.0 + distance * std::cos(bearing), 5.0 + distance * std::sin(bearing)};
  return p;
}

const Room3d::Action kStill{0.0, 0.0};

TEST(Room3dEnv, ObservesTheFlagAheadAndToTheLeft) {
  Room3d env = MakeEnv();
  Room3d::Obs o = env.ResetTo(Facing(3.0, 0.0));
  EXPECT_EQ(o[0], 1.0);          // visible
  EXPECT_NEAR(o[1], 0.0, 0.05);  // centred
  EXPECT_GT(o[2], 0.1);          // a size
  o = env.ResetTo(Facing(3.0, 15.0 * kPi / 180.0));
  EXPECT_EQ(o[0], 1.0);
  EXPECT_LT(o[1], -1.0 / 3.0);  // in the left third
  o = env.ResetTo(Facing(3.0, kPi));
  EXPECT_EQ(o[0], 0.0);  // behind: not visible
  EXPECT_EQ(o[1], 0.0);
  EXPECT_EQ(o[2], 0.0);
}

TEST(Room3dEnv, ShapingOnlyWhileTraining) {
  Room3d env = MakeEnv();
  Rng rng(1);
  Room3d::Obs o;
  env.set_training(true);
  env.ResetTo(Facing(3.0, 0.0));
  EXPECT_EQ(env.Step(kStill, rng, &o).reward, 5.0);  // middle third
  env.ResetTo(Facing(3.0, 15.0 * kPi / 180.0));
  EXPECT_EQ(env.Step(kStill, rng, &o).reward, 2.5);  // left third
  env.ResetTo(Facing(3.0, kPi));
  EXPECT_EQ(env.Step(kStill, rng, &o).reward, 0.0);  // not seen
  env.set_training(false);
  env.ResetTo(Facing(3.0, 0.0));
  EXPECT_EQ(env.Step(kStill, rng, &o).reward, 0.0);
  env.ResetTo(Facing(3.0, 15.0 * kPi / 180.0));
  EXPECT_EQ(env.Step(kStill, rng, &o).reward, 0.0);
  // shaping = off: none while training either.
  Room3dConfig off;
  off.shaping = false;
  Room3d env_off = MakeEnv(off);
  env_off.set_training(true);
  env_off.ResetTo(Facing(3.0, 0.0));
  EXPECT_EQ(env_off.Step(kStill, rng, &o).reward, 0.0);
}

TEST(Room3dEnv, AWallGivesMinusOneForThatMove) {
  Room3d env = MakeEnv();
  env.set_training(false);
  Rng rng(1);
  Room3d::Obs o;
  Placement p;
  p.robot = {0.5, 5.0, kPi};  // facing the x = 0 wall, 0.25 m from contact
  p.flag = {8.0, 5.0};        // behind: no shaping either way
  env.ResetTo(p);
  StepResult r = env.Step({0.0, 0.2}, rng, &o);  // stops short of the wall
  EXPECT_EQ(r.reward, 0.0);
  r = env.Step({0.0, 0.2}, rng, &o);  // hits it
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_FALSE(r.terminal);
  EXPECT_TRUE(env.last_move().hit_wall);
  EXPECT_DOUBLE_EQ(env.pose().x, 0.25);
  r = env.Step({kPi / 4, 0.0}, rng, &o);  // turning in place is free
  EXPECT_EQ(r.reward, 0.0);
}

TEST(Room3dEnv, TouchingTheFlagGivesTenAndEnds) {
  Room3dConfig c;
  c.shaping_middle = 100.0;  // not given on the terminal step
  Room3d env = MakeEnv(c);
  env.set_training(true);
  Rng rng(1);
  Room3d::Obs o;
  env.ResetTo(Facing(0.9, 0.0));
  const StepResult r = env.Step({0.0, 0.5}, rng, &o);
  EXPECT_TRUE(r.terminal);
  EXPECT_EQ(r.reward, 10.0);
  EXPECT_TRUE(env.last_move().touched_flag);
}

TEST(Room3dEnv, RespectsTheImageSize) {
  Room3dConfig c;
  c.width = 160;
  c.height = 120;
  Room3d env = MakeEnv(c);
  env.ResetTo(Facing(3.0, 0.0));
  // Red in the middle of the 160×120 frame (RGBA).
  const uint8_t* px = env.frame() + (60 * 160 + 80) * 4;
  EXPECT_GT(px[0], 150);
  EXPECT_LT(px[1], 80);
  EXPECT_EQ(env.features().visible, true);
}

TEST(Room3dEnv, EpisodesStopAtTheStepCap) {
  Room3dConfig c;
  c.max_steps = 7;
  c.flag_reward = 0.0;
  Room3d env = MakeEnv(c);
  LearnerParams lp;
  lp.lambda = lp.lambda_action = 0.5;
  EpisodeRunner<Room3d> runner(env, lp, 3);
  for (int e = 0; e < 30; ++e) EXPECT_LE(runner.LearningEpisode(e).steps, 7);
}

TEST(Room3dEnv, EvaluationUsesNoShapingAndItsOwnStream) {
  Room3dConfig c;
  c.flag_reward = 0.0;  // then a test return is -(wall hits): ≤ 0 without shaping
  c.wall_reward = -1.0;
  c.max_steps = 30;
  Room3d env = MakeEnv(c);
  LearnerParams lp;
  lp.lambda = lp.lambda_action = 0.5;
  EpisodeRunner<Room3d> a(env, lp, 4);
  double shaped = 0.0;
  for (int e = 0; e < 20; ++e) shaped += a.LearningEpisode(e).train_return;
  EXPECT_GT(shaped, 0.0);  // training saw the flag at least once and was paid for it
  const size_t states = a.learner().num_states();
  EXPECT_LE(a.Evaluate(5), 0.0);
  EXPECT_EQ(a.learner().num_states(), states);  // no widening while testing
  // Evaluation does not disturb the learning streams: a twin without it runs on the same.
  Room3d env2 = MakeEnv(c);
  EpisodeRunner<Room3d> b(env2, lp, 4);
  for (int e = 0; e < 20; ++e) b.LearningEpisode(e);
  const EpisodeStats sa = a.LearningEpisode(20), sb = b.LearningEpisode(20);
  EXPECT_EQ(sa.train_return, sb.train_return);
  EXPECT_EQ(sa.steps, sb.steps);
}

Job Room3dJob(uint64_t seed, int64_t episodes, int64_t eval_every) {
  auto job = MakeJob(Room3dSchema(),
                     {{"lambda", 0.5}, {"eval_every", eval_every}, {"eval_episodes", int64_t{3}}},
                     static_cast<int64_t>(seed), episodes);
  EXPECT_TRUE(job.ok()) << job.status().message();
  return *job;
}

std::vector<EpisodeStats> Curve(const Job& job, uint64_t* digest) {
  std::vector<EpisodeStats> rows;
  auto sum = RunJob(job, [&](const EpisodeStats& e) { rows.push_back(e); });
  EXPECT_TRUE(sum.ok()) << sum.status().message();
  *digest = sum->digest;
  return rows;
}

TEST(Room3dJob, AWholeJobTwiceIsBitIdentical) {
  const Job job = Room3dJob(11, 12, 4);
  uint64_t d1 = 0, d2 = 0, d3 = 0;
  const auto a = Curve(job, &d1);
  const auto b = Curve(job, &d2);
  ASSERT_EQ(a.size(), 12u);
  EXPECT_EQ(d1, d2);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].train_return, b[i].train_return);
    EXPECT_EQ(a[i].steps, b[i].steps);
    EXPECT_EQ(a[i].has_test(), (i + 1) % 4 == 0);
    if (a[i].has_test()) {
      EXPECT_EQ(a[i].test_return, b[i].test_return);
    }
  }
  Curve(Room3dJob(12, 12, 4), &d3);
  EXPECT_NE(d1, d3);
}

}  // namespace
}  // namespace room3d
}  // namespace dpw
