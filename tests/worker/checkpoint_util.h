// Helpers of the checkpoint tests: jobs, straight runs, runs stopped at an episode.
#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "common/job.h"
#include "envs/room3d/room3d_config.h"
#include "envs/treasure_hunt/treasure_hunt.h"
#include "worker/job/checkpoint.h"
#include "worker/job/job_runner.h"

namespace dpw::testing {

// Returns the Treasure Hunt job of these values (evaluation every `eval_every`).
inline Job TreasureJob(const std::string& variant, double lambda, int64_t init, int64_t seed,
                       int64_t episodes, int64_t eval_every = 0) {
  auto job = MakeJob(TreasureHuntSchema(),
                     {{"lambda", lambda},
                      {"init", init},
                      {"variant", variant},
                      {"eval_every", eval_every},
                      {"eval_episodes", int64_t{3}}},
                     seed, episodes);
  EXPECT_TRUE(job.ok()) << job.status().message();
  return *job;
}

// Returns a small-image room3d job.
inline Job RoomJob(double lambda, int64_t init, int64_t seed, int64_t episodes,
                   int64_t eval_every) {
  auto job = MakeJob(Room3dSchema(),
                     {{"lambda", lambda},
                      {"init", init},
                      {"width", int64_t{32}},
                      {"height", int64_t{24}},
                      {"max_steps", int64_t{40}},
                      {"eval_every", eval_every},
                      {"eval_episodes", int64_t{2}}},
                     seed, episodes);
  EXPECT_TRUE(job.ok()) << job.status().message();
  return *job;
}

// Returns true iff the rows are equal field by field, doubles bit for bit.
inline bool SameRow(const EpisodeStats& a, const EpisodeStats& b) {
  return a.episode == b.episode && a.steps == b.steps && a.n_states == b.n_states &&
         a.n_actions == b.n_actions &&
         std::memcmp(&a.train_return, &b.train_return, sizeof(double)) == 0 &&
         std::memcmp(&a.test_return, &b.test_return, sizeof(double)) == 0;
}

// One run's rows, summary and the checkpoints it emitted.
struct RunResult {
  std::vector<EpisodeStats> rows;
  JobSummary summary;
  std::vector<std::vector<uint8_t>> records;
  std::vector<int64_t> record_episodes;
};

// Runs `job` with `opt` (its on_checkpoint replaced to collect the records) and, when
// stop_at >= 0, sets the stop flag once episode stop_at − 1 is done (at once for 0).
inline RunResult RunWith(const Job& job, RunJobOptions opt, int64_t stop_at = -1) {
  RunResult run;
  std::atomic<bool> stop{stop_at == 0};
  if (stop_at >= 0) opt.stop = &stop;
  opt.on_checkpoint = [&](std::vector<uint8_t> record, int64_t next) {
    run.records.push_back(std::move(record));
    run.record_episodes.push_back(next);
  };
  auto s = RunJob(
      job,
      [&](const EpisodeStats& e) {
        run.rows.push_back(e);
        if (e.episode + 1 == stop_at) stop.store(true);
      },
      opt);
  EXPECT_TRUE(s.ok()) << s.status().message();
  if (s.ok()) run.summary = *s;
  return run;
}

// Returns the straight run of `job` (no checkpoints).
inline RunResult Straight(const Job& job) {
  RunResult run;
  auto s = RunJob(job, [&](const EpisodeStats& e) { run.rows.push_back(e); });
  EXPECT_TRUE(s.ok()) << s.status().message();
  if (s.ok()) run.summary = *s;
  return run;
}

// Resumes `job` from `record` in fresh objects; returns its rows and summary.
inline RunResult Resume(const Job& job, const std::vector<uint8_t>& record) {
  RunResult run;
  auto c = DecodeCheckpoint(record, job);
  EXPECT_TRUE(c.ok()) << c.status().message();
  if (!c.ok()) return run;
  RunJobOptions opt;
  opt.resume = &*c;
  auto s = RunJob(
      job, [&](const EpisodeStats& e) { run.rows.push_back(e); }, opt);
  EXPECT_TRUE(s.ok()) << s.status().message();
  if (s.ok()) run.summary = *s;
  return run;
}

}  // namespace dpw::testing
