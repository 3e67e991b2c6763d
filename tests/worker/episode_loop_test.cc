// The episode loop: truncation is not terminal, evaluation changes nothing it must not.
#include "worker/job/episode_loop.h"

#include <gtest/gtest.h>

#include <vector>

#include "common/box.h"
#include "envs/env.h"

namespace dpw {
namespace {

// A one-dimensional stand-in: the position never changes, every step pays 1, and the
// step is terminal only when configured so. Counts its calls.
class FixedPointEnv {
 public:
  static constexpr int kObsDim = 2;
  static constexpr int kActDim = 1;
  using Obs = Vec<2>;
  using Action = Vec<1>;
  FixedPointEnv(int64_t max_steps, bool terminal) : max_steps_(max_steps), terminal_(terminal) {}
  Box<2> observation_box() const { return {{0, 0}, {1, 1}}; }
  Box<1> action_box() const { return {{0}, {1}}; }
  int64_t max_steps() const { return max_steps_; }
  void set_training(bool t) { training_ = t; }
  Obs Reset(Rng&) { return {0.5, 0.5}; }
  StepResult Step(const Action&, Rng&, Obs* next) {
    *next = {0.5, 0.5};
    ++steps;
    if (!training_) ++eval_steps;
    return {1.0, terminal_};
  }
  int64_t steps = 0, eval_steps = 0;

 private:
  int64_t max_steps_;
  bool terminal_;
  bool training_ = true;
};

LearnerParams OneStateOneAction() {
  LearnerParams p;
  p.init = 1;
  p.lambda = 0.0;
  p.lambda_action = 0.0;
  p.alpha = 1.0;
  p.gamma = 0.5;
  return p;
}

TEST(EpisodeLoop, TruncatedStepBootstraps) {
  FixedPointEnv env(/*max_steps=*/1, /*terminal=*/false);
  EpisodeRunner<FixedPointEnv> runner(env, OneStateOneAction(), 1);
  EpisodeStats e = runner.LearningEpisode(0);
  EXPECT_EQ(e.steps, 1);
  EXPECT_EQ(e.train_return, 1.0);
  EXPECT_EQ(runner.learner().q(0, 0), 1.0);  // 1 + 0.5 · 0
  runner.LearningEpisode(1);
  EXPECT_EQ(runner.learner().q(0, 0), 1.5);  // 1 + 0.5 · 1: the cap did not end the value
}

TEST(EpisodeLoop, TerminalStepDoesNotBootstrap) {
  FixedPointEnv env(/*max_steps=*/1, /*terminal=*/true);
  EpisodeRunner<FixedPointEnv> runner(env, OneStateOneAction(), 1);
  runner.LearningEpisode(0);
  runner.LearningEpisode(1);
  EXPECT_EQ(runner.learner().q(0, 0), 1.0);
}

TEST(EpisodeLoop, StepCapTruncates) {
  FixedPointEnv env(/*max_steps=*/37, /*terminal=*/false);
  EpisodeRunner<FixedPointEnv> runner(env, OneStateOneAction(), 1);
  EXPECT_EQ(runner.LearningEpisode(0).steps, 37);
  EXPECT_EQ(env.steps, 37);
}

TEST(EpisodeLoop, EvaluationRunsGreedyWithoutLearning) {
  FixedPointEnv env(/*max_steps=*/10, /*terminal=*/false);
  LearnerParams p = OneStateOneAction();
  p.lambda = 0.5;
  p.lambda_action = 0.5;
  EpisodeRunner<FixedPointEnv> runner(env, p, 1);
  runner.LearningEpisode(0);
  const auto& l = runner.learner();
  const uint64_t visits = l.visits(0);
  const size_t actions = l.total_actions(), states = l.num_states();
  const double q = l.q(0, 0);
  EXPECT_EQ(runner.Evaluate(3), 10.0);  // 10 steps of reward 1, mean over 3 episodes
  EXPECT_EQ(env.eval_steps, 30);
  EXPECT_EQ(l.visits(0), visits);
  EXPECT_EQ(l.total_actions(), actions);
  EXPECT_EQ(l.num_states(), states);
  EXPECT_EQ(l.q(0, 0), q);
}

TEST(EpisodeLoop, EvaluationScheduleFillsTestReturn) {
  FixedPointEnv env(5, false);
  std::vector<EpisodeStats> rows;
  RunEpisodes(env, OneStateOneAction(), EvalSchedule{3, 2}, 1, 10,
              [&](const EpisodeStats& e) { rows.push_back(e); });
  ASSERT_EQ(rows.size(), 10u);
  for (const auto& e : rows) EXPECT_EQ(e.has_test(), (e.episode + 1) % 3 == 0) << e.episode;
  EXPECT_EQ(rows[2].test_return, 5.0);
}

TEST(EpisodeLoop, EvaluationDoesNotPerturbLearning) {
  // The learning curve is the same with and without evaluation points: evaluation uses
  // its own stream and changes no learner state.
  FixedPointEnv e1(20, false), e2(20, false);
  LearnerParams p = OneStateOneAction();
  p.lambda = 0.5;
  p.lambda_action = 0.5;
  p.init = 3;
  std::vector<double> a, b;
  RunEpisodes(e1, p, EvalSchedule{0, 1}, 4, 30, [&](const EpisodeStats& e) { a.push_back(e.n_actions); });
  RunEpisodes(e2, p, EvalSchedule{2, 3}, 4, 30, [&](const EpisodeStats& e) { b.push_back(e.n_actions); });
  EXPECT_EQ(a, b);
}

TEST(EpisodeLoop, StopFlagEndsAfterWholeEpisode) {
  FixedPointEnv env(5, false);
  std::atomic<bool> stop{false};
  int64_t seen = 0;
  const int64_t ran = RunEpisodes(env, OneStateOneAction(), EvalSchedule{}, 1, 100,
                                  [&](const EpisodeStats&) {
                                    if (++seen == 7) stop = true;
                                  },
                                  &stop);
  EXPECT_EQ(ran, 7);
  EXPECT_EQ(env.steps, 35);
}

}  // namespace
}  // namespace dpw
