// Runs one assigned attempt on the calling slot thread: the job, its rows streamed as
// curve chunks, and its end reported.
#pragma once

#include "worker/service/dds_edge.h"
#include "worker/service/task_queue.h"
#include "worker/service/worker_service.h"

namespace dpw {

// Runs `task` to its end (or until task.cancel), publishing its rows through `edge` at
// least every opt.chunk_interval_s or opt.chunk_rows rows; a success ends with the last
// chunk carrying the digest, a failure or an interruption with a job status. Errors of
// publishing are logged.
void RunAttempt(WorkerEdge& edge, const WorkerOptions& opt, Task& task);

}  // namespace dpw
