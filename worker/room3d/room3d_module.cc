// The room3d module's job entry (room3d_module.h): RunJobOn instantiated for room3d::Room3d.
#include "worker/room3d/room3d_module.h"

#include <utility>

#include "envs/room3d/room3d.h"

#define DPW_MODULE_EXPORT __attribute__((visibility("default")))

extern "C" {

DPW_MODULE_EXPORT const char* dpw_room3d_module_abi() {
  static const std::string abi = dpw::Room3dModuleAbi();
  return abi.c_str();
}

DPW_MODULE_EXPORT void dpw_room3d_run_job(const dpw::Job* job, const dpw::RunJobOptions* opt,
                                          const dpw::EpisodeSink* sink, dpw::JobTotals* totals,
                                          dpw::JobSummary* sum, dpw::StatusOr<int64_t>* next) {
  auto made = dpw::room3d::Room3d::Create(dpw::Room3dConfig::FromParamSet(job->params));
  if (!made.ok()) {
    *next = made.status();
    return;
  }
  dpw::room3d::Room3d env = std::move(made).value();
  *next = dpw::RunJobOn(env, *job, *opt, totals, *sink, sum);
}

}  // extern "C"
