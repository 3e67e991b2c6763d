// `dpw-worker` serving: slot threads running assigned jobs, a queue of assigned jobs
// beyond the busy slots, curve chunks streamed while a job runs, and a clean stop.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "common/status.h"
#include "idl/protocol.h"

namespace dpw {

// How the worker serves. Value type.
struct WorkerOptions {
  std::string name;          // worker id prefix; default the host name
  int64_t slots = 1;         // slot threads
  dds::Options dds;
  std::string coordinator_id;     // non-empty: serve this coordinator alone …
  std::string coordinator_guid;   // … whose participant has this GUID (hex)
  double chunk_interval_s = protocol::kChunkIntervalS;  // a running job publishes its rows
                                                        // at least this often
  int64_t chunk_rows = 2000;      // … or every this many rows
  std::string heartbeat;          // a file touched about once a second while serving
};

// Serves jobs until `stop` becomes true or a shutdown control message arrives (from the
// coordinator it serves alone; a worker that serves any coordinator ignores them). On stop,
// each running job ends after its current episode, its rows so far are published and it
// is reported interrupted; queued jobs are reported interrupted too. Returns the status
// of the DDS side (ok on a clean stop).
Status ServeWorker(const WorkerOptions& options, const std::atomic<bool>& stop);

}  // namespace dpw
