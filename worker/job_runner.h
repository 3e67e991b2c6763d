// Runs one job in this thread: the task's env × the DPW learner → one row per episode.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>

#include "common/curve.h"
#include "common/job.h"
#include "common/status.h"

namespace dpw {

// What a finished (or stopped) job produced besides its rows. Value type.
struct JobSummary {
  int64_t episodes = 0;       // episodes run (== job.episodes unless stopped)
  int64_t total_steps = 0;    // Σ steps
  double final_mean = 0.0;    // mean train_return of the last min(20, episodes) episodes
  int64_t n_states = 0;       // |S| at the end
  int64_t n_actions = 0;      // Σ|A(s)| at the end
  uint64_t digest = 0;        // CurveDigest of every row
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;   // this thread's CPU time
};

// Called once per episode, in order.
using EpisodeSink = std::function<void(const EpisodeStats&)>;

// Runs `job`, calling `sink` after every episode. Stops after the current episode when
// `stop` becomes true. Returns the summary, or an error for an unknown task.
StatusOr<JobSummary> RunJob(const Job& job, const EpisodeSink& sink,
                            const std::atomic<bool>* stop = nullptr);

}  // namespace dpw
