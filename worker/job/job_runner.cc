#include "worker/job/job_runner.h"

#include <chrono>
#include <ctime>

#include "worker/job/job_run_on.h"
#include "worker/job/task_runner.h"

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
  const TaskRunner* runner = FindTaskRunner(job.task);
  if (runner == nullptr) return Status::InvalidArgument("task: unknown task '" + job.task + "'");
  // A task may load code first (room3d's renderer lives in a module, room3d_module.h),
  // before the clocks start: loading it is the process's cost, not the job's.
  if (runner->prepare != nullptr) {
    if (Status st = runner->prepare(); !st.ok()) return st;
  }
  const auto wall0 = Clock::now();
  const double cpu0 = ThreadCpuSeconds();
  JobSummary sum;
  JobTotals totals;
  const StatusOr<int64_t> next = runner->run(job, opt, &totals, sink, &sum);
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
