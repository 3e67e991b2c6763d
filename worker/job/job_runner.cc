#include "worker/job/job_runner.h"

#include <chrono>
#include <ctime>

#include "envs/treasure_hunt/treasure_hunt.h"
#include "worker/job/job_run_on.h"
#include "worker/room3d/room3d_module.h"

namespace dpw {
namespace {

using Clock = std::chrono::steady_clock;

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

StatusOr<JobSummary> RunJob(const Job& job, const EpisodeSink& sink,
                            const std::atomic<bool>* stop) {
  RunJobOptions options;
  options.stop = stop;
  return RunJob(job, sink, options);
}

StatusOr<JobSummary> RunJob(const Job& job, const EpisodeSink& sink, const RunJobOptions& opt) {
  // The renderer lives in a module loaded on the first room3d job (room3d_module.h),
  // before the clocks start: loading it is the process's cost, not the job's.
  const Room3dModule* module = job.task == "room3d" ? &LoadRoom3dModule() : nullptr;
  const auto wall0 = Clock::now();
  const double cpu0 = ThreadCpuSeconds();
  JobSummary sum;
  JobTotals totals;
  StatusOr<int64_t> next = Status::Internal("unreachable");
  if (job.task == "treasure_hunt") {
    TreasureHunt env(TreasureHuntConfig::FromParamSet(job.params));
    next = RunJobOn(env, job, opt, &totals, sink, &sum);
  } else if (job.task == "room3d") {
    if (module->run_job == nullptr) return Status::Internal(module->error);
    module->run_job(&job, &opt, &sink, &totals, &sum, &next);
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
