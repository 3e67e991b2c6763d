#include "worker/service/worker_service.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "common/rng.h"
#include "common/version.h"
#include "worker/service/dds_edge.h"
#include "worker/service/worker_loop.h"

namespace dpw {
namespace {

std::string HostName() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "localhost";
  return buf;
}

}  // namespace

Status ServeWorker(const WorkerOptions& opt, const std::atomic<bool>& stop) {
  WorkerInfo info;
  info.host = HostName();
  // Unique per process start: a restarted worker is a new worker.
  char suffix[9];
  std::snprintf(suffix, sizeof suffix, "%08x",
                static_cast<unsigned>(SplitMix64(static_cast<uint64_t>(
                    std::chrono::steady_clock::now().time_since_epoch().count() ^
                    (static_cast<uint64_t>(getpid()) << 32)))));
  info.worker_id =
      (opt.name.empty() ? info.host : opt.name) + ":" + std::to_string(getpid()) + ":" + suffix;
  info.version = kDpwVersion;
  info.pid = getpid();
  info.slots = opt.slots;
  info.serves = opt.coordinator_id;
  auto edge = WorkerEdge::Create(opt.dds, info.worker_id, opt.coordinator_guid);
  if (!edge.ok()) return edge.status();
  WorkerLoop loop(**edge, opt, std::move(info));
  return loop.Run(stop);
}

}  // namespace dpw
