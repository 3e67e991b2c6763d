#include "worker/run_attempt.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include <spdlog/spdlog.h>

#include "worker/job_runner.h"

namespace dpw {

void RunAttempt(WorkerEdge& edge, const WorkerOptions& opt, Task& task) {
  using Clock = std::chrono::steady_clock;
  const AssignedJob& a = task.a;
  std::vector<EpisodeStats> buf;
  buf.reserve(static_cast<size_t>(std::min<int64_t>(opt.chunk_rows, a.job.episodes)));
  int64_t first = 0;
  auto last = Clock::now();
  Status pub;
  auto flush = [&](const WorkerEdge::Final* final) {
    if ((buf.empty() && !final) || !pub.ok()) return;
    task.reported = true;
    pub = edge.PublishChunk(a, first, buf.data(), buf.size(), final);
    first += static_cast<int64_t>(buf.size());
    buf.clear();
    last = Clock::now();
  };
  auto sink = [&](const EpisodeStats& e) {
    buf.push_back(e);
    // Keep the tail for the final chunk: a one-chunk job is one message.
    if (e.episode + 1 == a.job.episodes) return;
    if (static_cast<int64_t>(buf.size()) >= opt.chunk_rows ||
        std::chrono::duration<double>(Clock::now() - last).count() >= opt.chunk_interval_s)
      flush(nullptr);
  };
  auto summary = RunJob(a.job, sink, &task.cancel);
  AttemptReport end;
  end.job_id = a.job_id;
  end.attempt = a.attempt;
  Status st;
  if (!summary.ok()) {
    end.kind = AttemptKind::kFailed;
    end.episodes = first;
    end.error = summary.status().message();
    task.reported = true;
    st = edge.PublishEnd(a.coordinator_id, end);
  } else if (summary->episodes < a.job.episodes) {
    flush(nullptr);
    end.kind = AttemptKind::kInterrupted;
    end.episodes = summary->episodes;
    end.cpu_seconds = summary->cpu_seconds;
    end.digest = summary->digest;
    end.error = "interrupted by the worker";
    task.reported = true;
    st = edge.PublishEnd(a.coordinator_id, end);
  } else {
    const WorkerEdge::Final final{summary->digest, summary->cpu_seconds};
    flush(&final);
  }
  if (!pub.ok() || !st.ok())
    spdlog::error("job {} attempt {}: {}", a.job_id, a.attempt, (!pub.ok() ? pub : st).message());
}

}  // namespace dpw
