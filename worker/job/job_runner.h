// Runs one job in this thread: the task's env × the DPW learner → one row per episode;
// optionally from a checkpoint, emitting checkpoints at episode boundaries.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "common/curve.h"
#include "common/job.h"
#include "common/status.h"
#include "worker/job/checkpoint.h"

namespace dpw {

// What a finished (or stopped) job produced besides its rows. Value type.
struct JobSummary {
  int64_t episodes = 0;       // the next episode to run: == job.episodes unless stopped
                              // (counts the episodes before a resumed checkpoint too)
  int64_t first_episode = 0;  // the episode this run started at (0, or a checkpoint's)
  int64_t total_steps = 0;    // Σ steps of episodes [0, episodes)
  double final_mean = 0.0;    // mean train_return of the last min(20, episodes) episodes
  int64_t n_states = 0;       // |S| at the end
  int64_t n_actions = 0;      // Σ|A(s)| at the end
  uint64_t digest = 0;        // CurveDigest of every row [0, episodes)
  double wall_seconds = 0.0;  // this run's
  double cpu_seconds = 0.0;   // this run's thread CPU time
};

// Called once per episode, in order.
using EpisodeSink = std::function<void(const EpisodeStats&)>;

// When a running job emits checkpoints: at the first episode boundary at which either
// `every_episodes` episodes have run (0 = no episode trigger) or `every_seconds` of this
// run's wall time have passed (<= 0 = no time trigger) since the start or the last
// checkpoint. Value type.
struct CheckpointPolicy {
  int64_t every_episodes = 0;
  double every_seconds = 30.0;
};

// Called with an encoded checkpoint record (EncodeCheckpoint) and the episode it resumes
// at, after the rows of every earlier episode went to the EpisodeSink.
using CheckpointSink = std::function<void(std::vector<uint8_t> record, int64_t next_episode)>;

// How RunJob runs a job beyond the job itself. Value type; every field optional.
struct RunJobOptions {
  // Stops the job after the current episode when it becomes true.
  const std::atomic<bool>* stop = nullptr;
  // Continue from this checkpoint of the job (DecodeCheckpoint(record, job)): rows are
  // produced from its next_episode on and the summary covers the whole curve.
  const Checkpoint* resume = nullptr;
  // Receives the checkpoints; none are made (no cost) when empty.
  CheckpointSink on_checkpoint;
  CheckpointPolicy policy;
  // Also emit a checkpoint at the boundary where `stop` ended the job early.
  bool checkpoint_on_stop = true;
};

// Runs `job`, calling `sink` after every episode. Stops after the current episode when
// `stop` becomes true. Returns the summary, or an error for an unknown task.
StatusOr<JobSummary> RunJob(const Job& job, const EpisodeSink& sink,
                            const std::atomic<bool>* stop = nullptr);

// Runs `job` per `options` (see RunJobOptions). Returns the summary, or an error for an
// unknown task or a resume checkpoint that does not fit the job (then no row was produced).
StatusOr<JobSummary> RunJob(const Job& job, const EpisodeSink& sink, const RunJobOptions& options);

}  // namespace dpw
