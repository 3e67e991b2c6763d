// Synthetic sweeps for the plot and compare tests: a λ × init grid of done jobs whose
// curves are given by a function, stored through the results store's API.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tests/coordinator/store_test_util.h"

namespace dpw::store_test {

// The shape of a synthetic sweep. Value type.
struct SyntheticSweep {
  std::string name = "synthetic";
  std::vector<double> lambdas = {0.0, 0.5};
  std::vector<int64_t> inits = {1, 5};  // empty: init is not a grid key
  int64_t seeds = 3;
  int64_t episodes = 20;
  int64_t eval_every = 0;  // > 0: a test return after every eval_every-th episode
  // train_return of (λ, init, seed, episode); test_return is train + 1.
  std::function<double(double, int64_t, int64_t, int64_t)> value = [](double lambda, int64_t init,
                                                                      int64_t seed, int64_t e) {
    return 10.0 * e * (1 + lambda) + init + 0.5 * static_cast<double>(seed % 3);
  };
  bool done = true;  // false: the jobs are recorded but none ran
};

// Stores `sw` in `store`: cells in row-major order, λ outermost, seeds innermost.
inline void AddSyntheticSweep(ResultsWriter& store, const SyntheticSweep& sw) {
  std::vector<NewJob> jobs;
  std::vector<int64_t> inits = sw.inits.empty() ? std::vector<int64_t>{1} : sw.inits;
  for (double lambda : sw.lambdas)
    for (int64_t init : inits)
      for (int64_t seed = 0; seed < sw.seeds; ++seed) {
        std::map<std::string, ParamValue> cell = {{"lambda", lambda}};
        if (!sw.inits.empty()) cell["init"] = init;
        std::map<std::string, ParamValue> fixed = {{"eval_every", sw.eval_every}};
        if (sw.inits.empty()) fixed["init"] = init;
        jobs.push_back(MakeNewJob(cell, seed, sw.episodes, fixed));
      }
  ASSERT_TRUE(store.PutSweep(MakeSweep(sw.name, static_cast<int64_t>(jobs.size()))).ok());
  ASSERT_TRUE(store.AddSweepJobs(sw.name, jobs).ok());
  if (!sw.done) return;
  for (const NewJob& j : jobs) {
    const double lambda = std::get<double>(j.cell.at("lambda"));
    const int64_t init = std::get<int64_t>(j.job.params.values().at("init"));
    std::vector<EpisodeStats> rows;
    for (int64_t e = 0; e < sw.episodes; ++e) {
      const double v = sw.value(lambda, init, static_cast<int64_t>(j.job.seed), e);
      const bool eval = sw.eval_every > 0 && (e + 1) % sw.eval_every == 0;
      rows.push_back(Ep(e, v, eval ? v + 1.0 : NAN));
    }
    ASSERT_TRUE(store.JobAssigned(j.id, 1, "w").ok());
    ASSERT_TRUE(store.AppendCurve(j.id, rows.data(), rows.size()).ok());
    ASSERT_TRUE(store.JobDone(j.id, 1, 0.01).ok());
  }
  ASSERT_TRUE(store.Flush().ok());
}

// A sweep over any grid of treasure_hunt keys (first key outermost, seeds innermost) with
// `fixed` values, whose train_return is `value(params, seed, episode)`. Value type.
struct GridSweep {
  std::string name = "grid";
  std::vector<std::pair<std::string, std::vector<ParamValue>>> grid;
  std::map<std::string, ParamValue> fixed;
  int64_t seeds = 3;
  int64_t first_seed = 0;
  int64_t episodes = 10;
  std::function<double(const std::map<std::string, ParamValue>&, int64_t, int64_t)> value =
      [](const std::map<std::string, ParamValue>&, int64_t seed, int64_t e) {
        return static_cast<double>(e + seed);
      };
};

// Stores `sw` in `store`, every job done; returns its jobs in membership order.
inline std::vector<NewJob> AddGridSweep(ResultsWriter& store, const GridSweep& sw) {
  std::vector<std::map<std::string, ParamValue>> cells = {{}};
  for (const auto& [key, values] : sw.grid) {
    std::vector<std::map<std::string, ParamValue>> next;
    for (const auto& c : cells)
      for (const auto& v : values) {
        auto n = c;
        n[key] = v;
        next.push_back(n);
      }
    cells = next;
  }
  std::vector<NewJob> jobs;
  for (const auto& c : cells)
    for (int64_t seed = sw.first_seed; seed < sw.first_seed + sw.seeds; ++seed)
      jobs.push_back(MakeNewJob(c, seed, sw.episodes, sw.fixed));
  EXPECT_TRUE(store.PutSweep(MakeSweep(sw.name, static_cast<int64_t>(jobs.size()))).ok());
  EXPECT_TRUE(store.AddSweepJobs(sw.name, jobs).ok());
  auto states = store.LoadSweepJobStates(sw.name);
  EXPECT_TRUE(states.ok());
  for (size_t k = 0; k < jobs.size(); ++k) {
    const NewJob& j = jobs[k];
    // A job shared with an earlier sweep is done already.
    if (states.ok() && (*states)[k].state == JobState::kDone) continue;
    std::vector<EpisodeStats> rows;
    for (int64_t e = 0; e < sw.episodes; ++e)
      rows.push_back(Ep(e, sw.value(j.job.params.values(), static_cast<int64_t>(j.job.seed), e)));
    EXPECT_TRUE(store.JobAssigned(j.id, 1, "w").ok());
    EXPECT_TRUE(store.AppendCurve(j.id, rows.data(), rows.size()).ok());
    EXPECT_TRUE(store.JobDone(j.id, 1, 0.01).ok());
  }
  EXPECT_TRUE(store.Flush().ok());
  return jobs;
}

}  // namespace dpw::store_test
