// The learner × environment loop of one job: learning episodes, evaluation points,
// one EpisodeStats per learning episode. The env is a template argument (no virtual call
// per step); the loop knows nothing of tasks, DDS or output formats.
#pragma once

#include <atomic>
#include <cstdint>

#include "common/curve.h"
#include "common/learner_params.h"
#include "common/rng.h"
#include "worker/learner/dpw_learner.h"

namespace dpw {

// The evaluation schedule: after every `every` learning episodes (0 = never), run
// `episodes` greedy episodes and record their mean return as test_return.
struct EvalSchedule {
  int64_t every = 0;
  int64_t episodes = 10;
};

// Runs `episodes` learning episodes of a DPW learner on `env` with job seed `seed`,
// calling sink(const EpisodeStats&) after each. Stops early, after a whole episode, when
// `stop` becomes true. Returns the number of episodes run. Deterministic: a pure
// function of (env config, params, eval, seed, episodes).
template <class Env, class Sink>
int64_t RunEpisodes(Env& env, const LearnerParams& params, const EvalSchedule& eval,
                    uint64_t seed, int64_t episodes, Sink&& sink,
                    const std::atomic<bool>* stop = nullptr) {
  using Learner = DpwLearner<Env::kObsDim, Env::kActDim>;
  Learner learner(params, env.observation_box(), env.action_box(),
                  Rng::ForStream(seed, RngStream::kLearner));
  Rng dynamics = Rng::ForStream(seed, RngStream::kDynamics);
  Rng placement = Rng::ForStream(seed, RngStream::kPlacement);
  Rng evaluation = Rng::ForStream(seed, RngStream::kEvaluation);
  const int64_t max_steps = env.max_steps();
  typename Env::Obs obs;

  int64_t e = 0;
  for (; e < episodes; ++e) {
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) break;
    env.set_training(true);
    uint32_t s = learner.NearestState(env.Reset(placement));
    double ret = 0.0;
    int64_t t = 0;
    while (t < max_steps) {
      const uint32_t a = learner.SelectAction(s);
      const StepResult r = env.Step(learner.action(s, a), dynamics, &obs);
      ++t;
      ret += r.reward;
      s = learner.Learn(s, a, obs, r.reward, r.terminal);
      if (r.terminal) break;
    }
    EpisodeStats stats;
    stats.episode = e;
    stats.train_return = ret;
    stats.steps = t;
    stats.n_states = static_cast<int64_t>(learner.num_states());
    stats.n_actions = static_cast<int64_t>(learner.total_actions());
    if (eval.every > 0 && (e + 1) % eval.every == 0) {
      env.set_training(false);
      double total = 0.0;
      for (int64_t j = 0; j < eval.episodes; ++j) {
        uint32_t es = learner.NearestState(env.Reset(evaluation));
        for (int64_t k = 0; k < max_steps; ++k) {
          const StepResult r =
              env.Step(learner.action(es, learner.GreedyAction(es, evaluation)), evaluation, &obs);
          total += r.reward;
          if (r.terminal) break;
          es = learner.NearestState(obs);
        }
      }
      stats.test_return = total / static_cast<double>(eval.episodes);
    }
    sink(static_cast<const EpisodeStats&>(stats));
  }
  return e;
}

}  // namespace dpw
