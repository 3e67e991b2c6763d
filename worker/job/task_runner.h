// The worker's side of a task's registration (docs/design.md "Adding a task"): how
// dpw-worker runs a job of the task. The schema side is envs/task_registry.h. Each task
// registers its runner in its own files with DPW_REGISTER_TASK_RUNNER, which instantiates
// RunJobOn for the task's env (the learner's inner loop stays a template: no virtual call
// per step); a task whose env lives in a module registers functions that load it.
#pragma once

#include <cstdint>
#include <string>

#include "common/job.h"
#include "common/status.h"
#include "worker/job/job_run_on.h"
#include "worker/job/job_runner.h"

namespace dpw {

// How a worker runs jobs of one task. Value type.
struct TaskRunner {
  // When set, called before the job's clocks start (loading a module is the process's
  // cost, not the job's): ok, or why this process cannot run the task.
  Status (*prepare)() = nullptr;
  // Runs `job` per `opt` as RunJobOn does: returns the next episode index or the error.
  StatusOr<int64_t> (*run)(const Job& job, const RunJobOptions& opt, JobTotals* totals,
                           const EpisodeSink& sink, JobSummary* sum) = nullptr;
};

// Registers a task's runner during static initialisation; aborts on a second runner of
// one task.
class TaskRunnerRegistrar {
 public:
  // Adds `runner` for the task of schema `schema()`.
  TaskRunnerRegistrar(const TaskSchema& (*schema)(), const TaskRunner& runner);
};

// Returns the runner of task `name`, or nullptr when this program has none.
const TaskRunner* FindTaskRunner(const std::string& name);

// Runs `job` on an `Env` built from `Config::FromParamSet(job.params)` (RunJobOn).
template <class Env, class Config>
StatusOr<int64_t> RunTaskOn(const Job& job, const RunJobOptions& opt, JobTotals* totals,
                            const EpisodeSink& sink, JobSummary* sum) {
  Env env(Config::FromParamSet(job.params));
  return RunJobOn(env, job, opt, totals, sink, sum);
}

}  // namespace dpw

// Registers the runner of the task of schema function `schema_fn` whose env `Env` is
// built from a `Config` (Config::FromParamSet). In the task's own .cc file, linked as an
// object.
#define DPW_REGISTER_TASK_RUNNER(id, schema_fn, Env, Config)                 \
  static const ::dpw::TaskRunnerRegistrar dpw_task_runner_##id {             \
    schema_fn, ::dpw::TaskRunner { nullptr, &::dpw::RunTaskOn<Env, Config> } \
  }

// Registers a runner given as functions (prepare may be nullptr), e.g. one that loads a
// module.
#define DPW_REGISTER_TASK_RUNNER_FNS(id, schema_fn, prepare_fn, run_fn) \
  static const ::dpw::TaskRunnerRegistrar dpw_task_runner_##id {        \
    schema_fn, ::dpw::TaskRunner { prepare_fn, run_fn }                 \
  }
