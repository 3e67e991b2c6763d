// dpw-bench-checkpoint: checkpoint record size and encode/decode time for a Figure-1-sized
// job and long jobs, and the runner's overhead with periodic checkpoints.
// Usage: dpw-bench-checkpoint [long episodes (10000)] [overhead episodes (1000000)] [reps (3)]
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "envs/treasure_hunt/treasure_hunt.h"
#include "worker/job/checkpoint.h"
#include "worker/job/job_runner.h"

namespace dpw {
namespace {

// This thread's CPU seconds: on a shared, loaded machine wall time mostly measures the
// other processes.
double CpuNow() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Job FigOneJob(int64_t episodes, int64_t seed) {
  // examples/fig1.toml's largest cell: plain, λ = 0.5, init 5, C 1, α 0.15, γ 0.85.
  auto job = MakeJob(TreasureHuntSchema(),
                     {{"variant", std::string("plain")}, {"lambda", 0.5}, {"init", int64_t{5}}},
                     seed, episodes);
  if (!job.ok()) {
    std::fprintf(stderr, "error: %s\n", job.status().message().c_str());
    std::exit(1);
  }
  return *job;
}

// The checkpoint at the end of `job` (stopped before its last episode).
std::vector<uint8_t> LastRecord(const Job& job) {
  std::vector<uint8_t> rec;
  std::atomic<bool> stop{false};
  RunJobOptions opt;
  opt.stop = &stop;
  opt.on_checkpoint = [&](std::vector<uint8_t> r, int64_t) { rec = std::move(r); };
  auto s = RunJob(
      job,
      [&](const EpisodeStats& e) {
        if (e.episode + 2 == job.episodes) stop.store(true);
      },
      opt);
  if (!s.ok()) std::exit(1);
  return rec;
}

void SizeAndSpeed(const char* name, const Job& job, int reps) {
  const std::vector<uint8_t> rec = LastRecord(job);
  auto c = DecodeCheckpoint(rec, job);
  if (!c.ok()) {
    std::fprintf(stderr, "error: %s\n", c.status().message().c_str());
    std::exit(1);
  }
  std::vector<double> enc, dec;
  for (int r = 0; r < reps; ++r) {
    double t0 = CpuNow();
    auto again = EncodeCheckpoint(*c);
    enc.push_back(CpuNow() - t0);
    t0 = CpuNow();
    auto back = DecodeCheckpoint(again, job);
    dec.push_back(CpuNow() - t0);
    if (!back.ok()) std::exit(1);
  }
  const auto& l = c->loop.learner;
  std::printf(
      "%-34s |S| %7zu  sum|A| %9zu  record %9zu B  encode %8.3f ms  decode %8.3f ms (CPU)\n", name,
      l.num_states(), l.slots.size(), rec.size(), 1e3 * bench::Median(enc),
      1e3 * bench::Median(dec));
}

double RunSeconds(const Job& job, double every_seconds, int* checkpoints) {
  RunJobOptions opt;
  *checkpoints = 0;
  if (every_seconds > 0) {
    opt.policy.every_seconds = every_seconds;
    opt.on_checkpoint = [&](std::vector<uint8_t>, int64_t) { ++*checkpoints; };
  }
  int64_t rows = 0;
  auto count = [&](const EpisodeStats&) { ++rows; };
  auto s = RunJob(job, count, opt);
  if (!s.ok() || rows != job.episodes) std::exit(1);
  return s->cpu_seconds;
}

}  // namespace
}  // namespace dpw

int main(int argc, char** argv) {
  using namespace dpw;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each figure as it is measured
  const int64_t long_episodes = argc > 1 ? std::atoll(argv[1]) : 10000;
  const int64_t overhead_episodes = argc > 2 ? std::atoll(argv[2]) : 1000000;
  const int reps = argc > 3 ? std::atoi(argv[3]) : 3;
  std::printf(
      "checkpoint record of Treasure Hunt plain, lambda 0.5, init 5 (fig1's largest "
      "cell), taken before the last episode; medians of 21 encodes/decodes\n");
  SizeAndSpeed("fig1-sized job (300 episodes)", FigOneJob(300, 1), 21);
  SizeAndSpeed(("long job (" + std::to_string(long_episodes) + " episodes)").c_str(),
               FigOneJob(long_episodes, 1), 21);
  SizeAndSpeed(("long job (" + std::to_string(10 * long_episodes) + " episodes)").c_str(),
               FigOneJob(10 * long_episodes, 1), 21);
  std::printf("runner CPU time, %lld-episode job, medians of %d alternating runs\n",
              static_cast<long long>(overhead_episodes), reps);
  const Job job = FigOneJob(overhead_episodes, 2);
  std::vector<double> none, every30, every1;
  int n30 = 0, n1 = 0, n0 = 0;
  for (int r = 0; r < reps; ++r) {
    none.push_back(RunSeconds(job, 0, &n0));
    every30.push_back(RunSeconds(job, 30, &n30));
    every1.push_back(RunSeconds(job, 1, &n1));
  }
  const double base = bench::Median(none);
  std::printf("  no checkpoints            %8.3f s\n", base);
  std::printf("  every 30 s (%3d per run)  %8.3f s  ratio %.4f\n", n30, bench::Median(every30),
              bench::Median(every30) / base);
  std::printf("  every  1 s (%3d per run)  %8.3f s  ratio %.4f\n", n1, bench::Median(every1),
              bench::Median(every1) / base);
  return 0;
}
