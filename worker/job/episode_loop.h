// The learner × environment loop of one job: learning episodes and greedy evaluation
// episodes. The env is a template argument (no virtual call per step); the loop knows
// nothing of tasks, DDS or output formats.
#pragma once

#include <atomic>
#include <cstdint>

#include "common/curve.h"
#include "common/learner_params.h"
#include "common/rng.h"
#include "common/status.h"
#include "envs/env.h"
#include "worker/job/episode_loop_state.h"
#include "worker/learner/dpw_learner.h"

namespace dpw {

// The evaluation schedule: after every `every` learning episodes (0 = never), run
// `episodes` greedy episodes and record their mean return as test_return.
struct EvalSchedule {
  int64_t every = 0;
  int64_t episodes = 10;
};

// One job's learner, env and random streams (learner, dynamics, placement, evaluation,
// all derived from the job seed). Not thread-safe; one per job.
template <class Env>
class EpisodeRunner {
 public:
  using Learner = DpwLearner<Env::kObsDim, Env::kActDim>;

  // Creates the learner for `env` (which the runner uses, not owns) with job seed `seed`.
  EpisodeRunner(Env& env, const LearnerParams& params, uint64_t seed)
      : env_(env),
        learner_(params, env.observation_box(), env.action_box(),
                 Rng::ForStream(seed, RngStream::kLearner)),
        dynamics_(Rng::ForStream(seed, RngStream::kDynamics)),
        placement_(Rng::ForStream(seed, RngStream::kPlacement)),
        evaluation_(Rng::ForStream(seed, RngStream::kEvaluation)) {}

  // Runs one learning episode (Algorithm 2's inner loop) until a terminal step or the
  // env's step cap (truncation: the last update still bootstraps). Returns its stats
  // with `episode` = index and no test_return.
  EpisodeStats LearningEpisode(int64_t index) {
    env_.set_training(true);
    uint32_t s = learner_.NearestState(env_.Reset(placement_));
    double ret = 0.0;
    int64_t t = 0;
    const int64_t max_steps = env_.max_steps();
    while (t < max_steps) {
      const uint32_t a = learner_.SelectAction(s);
      const StepResult r = env_.Step(learner_.action(s, a), dynamics_, &obs_);
      ++t;
      ret += r.reward;
      s = learner_.Learn(s, a, obs_, r.reward, r.terminal);
      if (r.terminal) break;
    }
    EpisodeStats stats;
    stats.episode = index;
    stats.train_return = ret;
    stats.steps = t;
    stats.n_states = static_cast<int64_t>(learner_.num_states());
    stats.n_actions = static_cast<int64_t>(learner_.total_actions());
    return stats;
  }

  // Runs `episodes` greedy episodes (no learning, no widening, no shaping; placements,
  // noise and ties from the evaluation stream). Returns their mean return.
  double Evaluate(int64_t episodes) {
    double total = 0.0;
    for (int64_t j = 0; j < episodes; ++j) total += GreedyEpisode(evaluation_, NoObserver{});
    return total / static_cast<double>(episodes);
  }

  // Runs one greedy episode (no learning, no widening, no shaping) with every random draw
  // from `rng`, calling observer(const Env&, const StepResult*) after the reset (nullptr)
  // and after each step. Returns its return.
  template <class Observer>
  double GreedyEpisode(Rng& rng, Observer&& observer) {
    env_.set_training(false);
    double total = 0.0;
    const int64_t max_steps = env_.max_steps();
    uint32_t s = learner_.NearestState(env_.Reset(rng));
    observer(static_cast<const Env&>(env_), static_cast<const StepResult*>(nullptr));
    for (int64_t t = 0; t < max_steps; ++t) {
      const uint32_t a = learner_.GreedyAction(s, rng);
      const StepResult r = env_.Step(learner_.action(s, a), rng, &obs_);
      observer(static_cast<const Env&>(env_), &r);
      total += r.reward;
      if (r.terminal) break;
      s = learner_.NearestState(obs_);
    }
    return total;
  }

  // Writes everything this runner and its env carry into the next episode into *out.
  // Only between episodes; never on the step path.
  void SaveState(EpisodeLoopState* out) const {
    learner_.SaveTo(&out->learner);
    out->dynamics = dynamics_.state();
    out->placement = placement_.state();
    out->evaluation = evaluation_.state();
    out->env.clear();
    env_.SaveBoundaryState(&out->env);
  }

  // Continues from `st` (saved by SaveState of a runner of the same job). Requires a
  // runner just constructed for that job (see DpwLearner::RestoreFrom). Returns ok, or an
  // error naming what does not fit; after an error the runner must not be used.
  Status RestoreState(const EpisodeLoopState& st) {
    if (Status s = learner_.RestoreFrom(st.learner); !s.ok()) return s;
    if (Status s = env_.LoadBoundaryState(st.env); !s.ok()) return s;
    for (auto [rng, saved] : {std::pair<Rng*, const RngState*>{&dynamics_, &st.dynamics},
                              {&placement_, &st.placement},
                              {&evaluation_, &st.evaluation}}) {
      auto r = Rng::FromState(*saved);
      if (!r.ok()) return r.status();
      *rng = std::move(r).value();
    }
    return Status::Ok();
  }

  // Returns the learner (for inspection).
  const Learner& learner() const { return learner_; }
  // Returns the learner (for set-up such as pre-filling S).
  Learner& mutable_learner() { return learner_; }

 private:
  struct NoObserver {
    void operator()(const Env&, const StepResult*) const {}
  };

  Env& env_;
  Learner learner_;
  Rng dynamics_, placement_, evaluation_;
  typename Env::Obs obs_{};
};

// Runs learning episodes first, first + 1, …, episodes − 1 on `runner` (which holds the
// state reached after episode first − 1), evaluating per `eval`; calls
// sink(const EpisodeStats&) after each episode and then, unless it was the last,
// at_boundary(next episode index) (where the runner may be saved). Stops early, after a
// whole episode, when `stop` becomes true. Returns the index of the next episode to run
// (== episodes unless stopped).
template <class Env, class Sink, class Boundary>
int64_t RunEpisodesOn(EpisodeRunner<Env>& runner, const EvalSchedule& eval, int64_t first,
                      int64_t episodes, Sink&& sink, Boundary&& at_boundary,
                      const std::atomic<bool>* stop = nullptr) {
  int64_t e = first;
  for (; e < episodes; ++e) {
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) break;
    EpisodeStats stats = runner.LearningEpisode(e);
    if (eval.every > 0 && (e + 1) % eval.every == 0)
      stats.test_return = runner.Evaluate(eval.episodes);
    sink(static_cast<const EpisodeStats&>(stats));
    if (e + 1 < episodes) at_boundary(e + 1);
  }
  return e;
}

// Runs `episodes` learning episodes of a DPW learner on `env` with job seed `seed`,
// evaluating per `eval`, and calls sink(const EpisodeStats&) after each. Stops early,
// after a whole episode, when `stop` becomes true. Returns the number of episodes run.
// A pure function of (env config, params, eval, seed, episodes).
template <class Env, class Sink>
int64_t RunEpisodes(Env& env, const LearnerParams& params, const EvalSchedule& eval,
                    uint64_t seed, int64_t episodes, Sink&& sink,
                    const std::atomic<bool>* stop = nullptr) {
  EpisodeRunner<Env> runner(env, params, seed);
  auto no_boundary = [](int64_t) {};
  return RunEpisodesOn(runner, eval, 0, episodes, sink, no_boundary, stop);
}

}  // namespace dpw
