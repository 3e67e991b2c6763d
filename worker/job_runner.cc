#include "worker/job_runner.h"

#include <chrono>
#include <ctime>
#include <deque>

#include "common/job_id.h"
#include "common/learner_params.h"
#include "envs/room3d/room3d.h"
#include "envs/treasure_hunt/treasure_hunt.h"
#include "worker/episode_loop.h"

namespace dpw {
namespace {

using Clock = std::chrono::steady_clock;

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The running totals of one job's curve (what a summary and a checkpoint need).
struct Totals {
  CurveDigest digest;
  int64_t total_steps = 0;
  std::deque<double> window;  // the last kSummaryWindow train returns

  void Add(const EpisodeStats& e) {
    digest.Add(e);
    total_steps += e.steps;
    window.push_back(e.train_return);
    if (static_cast<int64_t>(window.size()) > kSummaryWindow) window.pop_front();
  }
};

// Runs the job on `env`: restores, runs, checkpoints. Returns the next episode index.
template <class Env>
StatusOr<int64_t> RunOn(Env& env, const Job& job, const RunJobOptions& opt, Totals* totals,
                        const EpisodeSink& sink, JobSummary* sum) {
  const LearnerParams learner = LearnerParams::FromParamSet(job.params);
  const EvalSchedule eval{job.params.Int("eval_every"), job.params.Int("eval_episodes")};
  EpisodeRunner<Env> runner(env, learner, job.seed);
  int64_t first = 0;
  if (opt.resume != nullptr) {
    const Checkpoint& c = *opt.resume;
    if (c.task != job.task || c.job_id != JobId(job) || c.episodes != job.episodes)
      return Status::InvalidArgument("checkpoint: not of this job");
    if (Status st = runner.RestoreState(c.loop); !st.ok()) return st;
    first = c.next_episode;
    totals->digest = CurveDigest::FromState(c.digest_state);
    totals->total_steps = c.total_steps;
    totals->window.assign(c.recent_returns.begin(), c.recent_returns.end());
  }
  sum->first_episode = first;

  auto on_episode = [&](const EpisodeStats& e) {
    totals->Add(e);
    sink(e);
  };
  const bool checkpoints = static_cast<bool>(opt.on_checkpoint);
  auto emit = [&](int64_t next) {
    Checkpoint c;
    c.task = job.task;
    c.job_id = JobId(job);
    c.episodes = job.episodes;
    c.next_episode = next;
    c.digest_state = totals->digest.value();
    c.total_steps = totals->total_steps;
    c.recent_returns.assign(totals->window.begin(), totals->window.end());
    runner.SaveState(&c.loop);
    opt.on_checkpoint(EncodeCheckpoint(c), next);
  };
  const CheckpointPolicy& pol = opt.policy;
  const bool by_time = checkpoints && pol.every_seconds > 0.0;
  const bool by_count = checkpoints && pol.every_episodes > 0;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(by_time ? pol.every_seconds : 0.0));
  Clock::time_point last = Clock::now();
  int64_t last_episode = first;
  auto at_boundary = [&](int64_t next) {
    if (!by_time && !by_count) return;
    const bool due = (by_count && next - last_episode >= pol.every_episodes) ||
                     (by_time && Clock::now() - last >= period);
    if (!due) return;
    emit(next);
    if (by_time) last = Clock::now();
    last_episode = next;
  };
  const int64_t next =
      RunEpisodesOn(runner, eval, first, job.episodes, on_episode, at_boundary, opt.stop);
  if (next < job.episodes && checkpoints && opt.checkpoint_on_stop) emit(next);
  sum->n_states = static_cast<int64_t>(runner.learner().num_states());
  sum->n_actions = static_cast<int64_t>(runner.learner().total_actions());
  return next;
}

}  // namespace

StatusOr<JobSummary> RunJob(const Job& job, const EpisodeSink& sink,
                            const std::atomic<bool>* stop) {
  RunJobOptions options;
  options.stop = stop;
  return RunJob(job, sink, options);
}

StatusOr<JobSummary> RunJob(const Job& job, const EpisodeSink& sink, const RunJobOptions& opt) {
  const auto wall0 = Clock::now();
  const double cpu0 = ThreadCpuSeconds();
  JobSummary sum;
  Totals totals;
  StatusOr<int64_t> next = Status::Internal("unreachable");
  if (job.task == "treasure_hunt") {
    TreasureHunt env(TreasureHuntConfig::FromParamSet(job.params));
    next = RunOn(env, job, opt, &totals, sink, &sum);
  } else if (job.task == "room3d") {
    auto made = room3d::Room3d::Create(Room3dConfig::FromParamSet(job.params));
    if (!made.ok()) return made.status();
    room3d::Room3d env = std::move(made).value();
    next = RunOn(env, job, opt, &totals, sink, &sum);
  } else {
    return Status::InvalidArgument("task: unknown task '" + job.task + "'");
  }
  if (!next.ok()) return next.status();
  sum.episodes = *next;
  sum.total_steps = totals.total_steps;
  double m = 0.0;
  for (double v : totals.window) m += v;
  sum.final_mean = totals.window.empty() ? 0.0 : m / static_cast<double>(totals.window.size());
  sum.digest = totals.digest.value();
  sum.cpu_seconds = ThreadCpuSeconds() - cpu0;
  sum.wall_seconds = std::chrono::duration<double>(Clock::now() - wall0).count();
  return sum;
}

}  // namespace dpw
