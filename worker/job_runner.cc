#include "worker/job_runner.h"

#include <chrono>
#include <ctime>
#include <deque>

#include "common/learner_params.h"
#include "envs/room3d/room3d.h"
#include "envs/treasure_hunt/treasure_hunt.h"
#include "worker/episode_loop.h"

namespace dpw {
namespace {

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

constexpr int64_t kFinalWindow = 20;

}  // namespace

StatusOr<JobSummary> RunJob(const Job& job, const EpisodeSink& sink,
                            const std::atomic<bool>* stop) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = ThreadCpuSeconds();
  const LearnerParams learner = LearnerParams::FromParamSet(job.params);
  const EvalSchedule eval{job.params.Int("eval_every"), job.params.Int("eval_episodes")};

  JobSummary sum;
  CurveDigest digest;
  std::deque<double> window;
  auto on_episode = [&](const EpisodeStats& e) {
    digest.Add(e);
    sum.total_steps += e.steps;
    sum.n_states = e.n_states;
    sum.n_actions = e.n_actions;
    window.push_back(e.train_return);
    if (static_cast<int64_t>(window.size()) > kFinalWindow) {
      window.pop_front();
    }
    sink(e);
  };

  if (job.task == "treasure_hunt") {
    TreasureHunt env(TreasureHuntConfig::FromParamSet(job.params));
    sum.episodes = RunEpisodes(env, learner, eval, job.seed, job.episodes, on_episode, stop);
  } else if (job.task == "room3d") {
    auto made = room3d::Room3d::Create(Room3dConfig::FromParamSet(job.params));
    if (!made.ok()) return made.status();
    room3d::Room3d env = std::move(made).value();
    sum.episodes = RunEpisodes(env, learner, eval, job.seed, job.episodes, on_episode, stop);
  } else {
    return Status::InvalidArgument("task: unknown task '" + job.task + "'");
  }

  double m = 0.0;
  for (double v : window) m += v;
  sum.final_mean = window.empty() ? 0.0 : m / static_cast<double>(window.size());
  sum.digest = digest.value();
  sum.cpu_seconds = ThreadCpuSeconds() - cpu0;
  sum.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return sum;
}

}  // namespace dpw
