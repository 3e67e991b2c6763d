// The room3d module (libdpw_room3d_runner.so): the room3d env with its renderer (OSMesa,
// which pulls in LLVM) and image code (OpenCV), and the room3d instantiation of the job
// runner and of render. dpw-worker loads it with dlopen on the first room3d job, so that
// every other start (run-one of a Treasure Hunt job, an idle or Treasure Hunt worker,
// --version) does not pay for loading those libraries (docs/room3d.md). The extern "C"
// functions below are the module's whole surface; they are called once per job (or per
// render), never per step: the episode loop is instantiated inside the module.
#pragma once

#include <cstdint>
#include <string>

#include "common/job.h"
#include "common/status.h"
#include "common/version.h"
#include "worker/job/job_run_on.h"
#include "worker/job/job_runner.h"

namespace dpw {

// What `dpw-worker render` asks of the module besides the job. Value type.
struct Room3dRenderOptions {
  const char* out = "render";  // output prefix: OUT.avi and OUT.png
  int64_t test_seed = -1;      // the test episode's placement seed (< 0: the job seed)
  double fps = 4.0;
  int video_scale = 4;
  int strip_scale = 2;
  int strip_columns = 6;
  int strip_max = 36;
  bool quiet = false;  // no progress or summary on stderr
};

// Returns the string a module and the program that loads it must agree on: the version
// and the sizes of the types passed between them (both are built from the same tree).
inline std::string Room3dModuleAbi() {
  return std::string(kDpwVersion) + "/" + std::to_string(sizeof(Job)) + "." +
         std::to_string(sizeof(RunJobOptions)) + "." + std::to_string(sizeof(JobSummary)) + "." +
         std::to_string(sizeof(JobTotals)) + "." + std::to_string(sizeof(Checkpoint)) + "." +
         std::to_string(sizeof(EpisodeSink)) + "." + std::to_string(sizeof(Room3dRenderOptions)) +
         "." + std::to_string(sizeof(StatusOr<int64_t>));
}

}  // namespace dpw

extern "C" {

// The module's entry points (resolved with dlsym by these names).

// Returns the module's Room3dModuleAbi() (static storage).
const char* dpw_room3d_module_abi();
// Runs the room3d job `job` per `opt` (RunJobOn<room3d::Room3d>) on the calling thread:
// *next receives the next episode index or the error (invalid config, renderer failure,
// a resume checkpoint not of this job).
void dpw_room3d_run_job(const dpw::Job* job, const dpw::RunJobOptions* opt,
                        const dpw::EpisodeSink* sink, dpw::JobTotals* totals, dpw::JobSummary* sum,
                        dpw::StatusOr<int64_t>* next);
// Runs `dpw-worker render` for the room3d job `job`: trains, records one greedy test
// episode, writes OUT.avi and OUT.png. Returns the exit code (0; 1 when a file cannot be
// written; 2 for a job the env rejects) and, unless 0, the message in *error.
int dpw_room3d_render(const dpw::Job* job, const dpw::Room3dRenderOptions* opt, std::string* error);

}  // extern "C"

namespace dpw {

// The module's functions, loaded once per process (thread-safe). Value type.
struct Room3dModule {
  decltype(&dpw_room3d_run_job) run_job = nullptr;
  decltype(&dpw_room3d_render) render = nullptr;
  std::string path;   // the file loaded
  std::string error;  // why loading failed (then the pointers are null), naming the paths tried
};

// Returns the loaded module: $DPW_ROOM3D_MODULE when set, else the first of
// libdpw_room3d_runner.so beside the executable, in ../lib and ../worker from it, and at
// its build path. Loads it on the first call only (std::call_once; a failure is kept too).
const Room3dModule& LoadRoom3dModule();

// Returns whether this process has loaded the module (for tests and logs).
bool Room3dModuleLoaded();

}  // namespace dpw
