// The per-env half of RunJob: restore, run the episodes, checkpoint. A template over the
// env type (the learner's inner loop is instantiated per env: no virtual call per step);
// job_runner.cc instantiates it for TreasureHunt, the room3d module (room3d_module.h) for
// room3d::Room3d.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>

#include "common/curve.h"
#include "common/job.h"
#include "common/job_id.h"
#include "common/learner_params.h"
#include "common/status.h"
#include "worker/job/checkpoint.h"
#include "worker/job/episode_loop.h"
#include "worker/job/job_runner.h"

namespace dpw {

// The running totals of one job's curve (what a summary and a checkpoint need).
struct JobTotals {
  CurveDigest digest;
  int64_t total_steps = 0;
  std::deque<double> window;  // the last kSummaryWindow train returns

  // Adds one episode's row.
  void Add(const EpisodeStats& e) {
    digest.Add(e);
    total_steps += e.steps;
    window.push_back(e.train_return);
    if (static_cast<int64_t>(window.size()) > kSummaryWindow) window.pop_front();
  }
};

// Runs `job` on `env` per `opt`: restores, runs, checkpoints; adds every row to *totals and
// `sink`; sets sum->first_episode, n_states, n_actions. Returns the next episode index, or
// an error for a resume checkpoint that does not fit the job.
template <class Env>
StatusOr<int64_t> RunJobOn(Env& env, const Job& job, const RunJobOptions& opt, JobTotals* totals,
                           const EpisodeSink& sink, JobSummary* sum) {
  using Clock = std::chrono::steady_clock;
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

}  // namespace dpw
