// What a worker announces about itself (the WorkerStatus topic as the project's own type):
// the worker builds it, the coordinator receives it.
#pragma once

#include <cstdint>
#include <string>

namespace dpw {

// One worker's announcement. Value type.
struct WorkerInfo {
  std::string worker_id;  // NAME:PID:SUFFIX, unique per process start
  std::string host, version;
  std::string serves;     // the one coordinator it takes work from; empty: any of its service
  int64_t pid = 0;
  int64_t slots = 0;   // slot threads
  int64_t busy = 0;    // jobs running
  int64_t queued = 0;  // jobs held, waiting for a slot
  uint64_t jobs_done = 0;
};

}  // namespace dpw
