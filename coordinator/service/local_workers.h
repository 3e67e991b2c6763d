// Worker processes the coordinator starts on this machine (`--local-workers N`).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "common/status.h"

namespace dpw {

// A set of `dpw-worker` child processes, one slot each. Reaped (SIGTERM, then SIGKILL
// past a deadline) on destruction. Not copyable.
class LocalWorkers {
 public:
  LocalWorkers() = default;
  ~LocalWorkers();
  LocalWorkers(const LocalWorkers&) = delete;
  LocalWorkers& operator=(const LocalWorkers&) = delete;

  // Starts `n` children running `worker_bin` with `args`, and `env` added to their
  // environment. Their stdout/stderr are the coordinator's.
  Status Start(int n, const std::string& worker_bin, const std::vector<std::string>& args,
               const std::map<std::string, std::string>& env);
  // Reaps children that exited; returns how many are still running.
  int Reap();
  // Waits up to `grace` for the children to exit by themselves (after they were told to
  // over DDS), then sends SIGTERM to the rest and waits up to `timeout` for them, then
  // SIGKILLs the rest.
  void Stop(std::chrono::milliseconds timeout,
            std::chrono::milliseconds grace = std::chrono::milliseconds(0));
  // Returns the number started.
  int started() const { return started_; }
  // Returns the pids still running.
  std::vector<pid_t> pids() const { return pids_; }

 private:
  std::vector<pid_t> pids_;
  int started_ = 0;
};

// Returns the dpw-worker executable to start: $DPW_WORKER, else `dpw-worker` beside this
// executable, else ../worker/dpw-worker (the build tree), else `dpw-worker` on PATH.
StatusOr<std::string> FindWorkerBinary();

}  // namespace dpw
