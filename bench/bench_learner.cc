// dpw-bench-learner: learner + Treasure Hunt throughput as |S| grows, nearest-neighbour
// cost of the linear scan and the grid, and the wall time of Figure-1-sized jobs.
// Prints medians over repeated runs; one thread. Usage: dpw-bench-learner [--quick]
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <vector>

#include "bench/bench_util.h"
#include "common/job.h"
#include "envs/treasure_hunt/treasure_hunt.h"
#include "worker/job/episode_loop.h"
#include "worker/job/job_runner.h"

namespace dpw {
namespace {

using Clock = std::chrono::steady_clock;

using bench::Median;

Job MakeTreasureJob(double lambda, int64_t init, int64_t seed, int64_t episodes) {
  auto job = MakeJob(TreasureHuntSchema(), {{"lambda", lambda}, {"init", init}}, seed, episodes);
  if (!job.ok()) {
    std::fprintf(stderr, "error: %s\n", job.status().message().c_str());
    std::exit(1);
  }
  return *job;
}

// ns per learner+env step with S pre-filled to `size` states (uniform in the room) and
// λ = λ' = 0 so that |S| and |A(s)| (5 init actions) hold during the measurement.
double NsPerStep(size_t size, int64_t steps, uint64_t seed) {
  const Job job = MakeTreasureJob(0.0, 5, static_cast<int64_t>(seed), 1);
  TreasureHunt env(TreasureHuntConfig::FromParamSet(job.params));
  EpisodeRunner<TreasureHunt> runner(env, LearnerParams::FromParamSet(job.params), seed);
  Rng fill(seed ^ 0xf111);
  while (runner.learner().num_states() < size)
    runner.mutable_learner().AddState({fill.Uniform(0, 15), fill.Uniform(0, 15)});
  int64_t done = 0, e = 0;
  // Warm-up episode, then the timed run.
  runner.LearningEpisode(e++);
  const auto t0 = Clock::now();
  while (done < steps) done += runner.LearningEpisode(e++).steps;
  const double ns = std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
  return ns / static_cast<double>(done);
}

// ns per nearest-neighbour query over `size` uniform points, linear or grid.
double NsPerQuery(size_t size, bool grid) {
  NearestIndex<2> index(Box<2>{{0, 0}, {15, 15}}, grid ? 1 : SIZE_MAX);
  Rng rng(size);
  for (size_t i = 0; i < size; ++i) index.Add({rng.Uniform(0, 15), rng.Uniform(0, 15)});
  std::vector<Vec<2>> queries(4096);
  for (auto& q : queries) q = {rng.Uniform(0, 15), rng.Uniform(0, 15)};
  const int reps = static_cast<int>(std::max<size_t>(20, 400000 / (size + 16)));
  uint64_t sink = 0;
  const auto t0 = Clock::now();
  for (int r = 0; r < reps; ++r)
    for (const auto& q : queries) sink += index.Nearest(q).index;
  const double ns = std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
  if (sink == 42) std::puts("");  // keep the loop
  return ns / (static_cast<double>(reps) * static_cast<double>(queries.size()));
}

struct JobTiming {
  double ms;
  double steps;
};

JobTiming TimeJobs(double lambda, int64_t init, int seeds) {
  std::vector<double> ms, steps;
  for (int seed = 0; seed < seeds; ++seed) {
    const Job job = MakeTreasureJob(lambda, init, seed, 300);
    auto s = RunJob(job, [](const EpisodeStats&) {});
    ms.push_back(s->wall_seconds * 1e3);
    steps.push_back(static_cast<double>(s->total_steps));
  }
  return {Median(ms), Median(steps)};
}

}  // namespace
}  // namespace dpw

int main(int argc, char** argv) {
  using namespace dpw;
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  if (argc > 1 && !quick) {
    std::fprintf(stderr, "usage: dpw-bench-learner [--quick]\n");
    return 2;
  }
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(sched_getcpu(), &one);
  sched_setaffinity(0, sizeof one, &one);  // one core, no migration
  const int reps = quick ? 3 : 7;
  const int64_t steps = quick ? 1'000'000 : 4'000'000;

  std::printf("# learner + Treasure Hunt, one core, |S| held by pre-filling (λ = λ' = 0, 5 actions)\n");
  std::printf("%10s %12s %12s %14s\n", "|S|", "ns/step", "Msteps/s", "vs |S|=100");
  double at100 = 0;
  for (size_t size : {10ul, 100ul, 1000ul, 10000ul, 100000ul}) {
    std::vector<double> v;
    for (int r = 0; r < reps; ++r) v.push_back(NsPerStep(size, steps, 1 + r));
    const double ns = Median(v);
    if (size == 100) at100 = ns;
    std::printf("%10zu %12.1f %12.2f %14s\n", size, ns, 1e3 / ns,
                at100 > 0 ? (std::to_string(ns / at100).substr(0, 5) + "x").c_str() : "-");
  }

  std::printf("\n# nearest neighbour over uniform 2-D points: linear scan vs grid (ns/query)\n");
  std::printf("%10s %12s %12s\n", "points", "linear", "grid");
  for (size_t size : {8ul, 16ul, 32ul, 48ul, 64ul, 128ul, 1000ul, 100000ul}) {
    std::vector<double> lin, grid;
    for (int r = 0; r < reps; ++r) {
      if (size <= 1000) lin.push_back(NsPerQuery(size, false));
      grid.push_back(NsPerQuery(size, true));
    }
    std::printf("%10zu %12s %12.1f\n", size,
                lin.empty() ? "-" : std::to_string(Median(lin)).substr(0, 6).c_str(), Median(grid));
  }

  std::printf("\n# Figure-1-sized jobs (plain, 300 episodes), median over %d seeds\n", quick ? 5 : 21);
  std::printf("%-22s %10s %12s %10s\n", "job", "ms", "steps", "ns/step");
  const int seeds = quick ? 5 : 21;
  struct Row {
    const char* name;
    double lambda;
    int64_t init;
  };
  for (const Row& row : {Row{"lambda=0.5 init=1", 0.5, 1}, Row{"lambda=0.5 init=5", 0.5, 5},
                         Row{"lambda=0 init=1", 0.0, 1}, Row{"lambda=0 init=5", 0.0, 5}}) {
    const JobTiming t = TimeJobs(row.lambda, row.init, seeds);
    std::printf("%-22s %10.3f %12.0f %10.1f\n", row.name, t.ms, t.steps, t.ms * 1e6 / t.steps);
  }
  return 0;
}
