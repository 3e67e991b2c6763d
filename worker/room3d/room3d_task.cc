// room3d's worker-side registration (worker/job/task_runner.h): its env and renderer live
// in the room3d module (room3d_module.h), loaded before the first room3d job's clocks
// start; the module runs RunJobOn<room3d::Room3d>.
#include "envs/room3d/room3d_config.h"
#include "worker/job/task_runner.h"
#include "worker/room3d/room3d_module.h"

namespace dpw {
namespace {

Status PrepareRoom3d() {
  const Room3dModule& module = LoadRoom3dModule();
  if (module.run_job == nullptr) return Status::Internal(module.error);
  return Status::Ok();
}

StatusOr<int64_t> RunRoom3d(const Job& job, const RunJobOptions& opt, JobTotals* totals,
                            const EpisodeSink& sink, JobSummary* sum) {
  StatusOr<int64_t> next = Status::Internal("unreachable");
  LoadRoom3dModule().run_job(&job, &opt, &sink, totals, sum, &next);
  return next;
}

}  // namespace
}  // namespace dpw

DPW_REGISTER_TASK_RUNNER_FNS(room3d, &::dpw::Room3dSchema, &::dpw::PrepareRoom3d,
                             &::dpw::RunRoom3d);
