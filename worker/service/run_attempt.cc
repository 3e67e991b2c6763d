#include "worker/service/run_attempt.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "worker/job/checkpoint.h"
#include "worker/job/job_runner.h"

namespace dpw {

void RunAttempt(WorkerEdge& edge, const WorkerOptions& opt, Task& task) {
  using Clock = std::chrono::steady_clock;
  const AssignedJob& a = task.a;
  AttemptReport end;
  end.job_id = a.job_id;
  end.attempt = a.attempt;
  RunJobOptions run;
  run.stop = &task.cancel;
  Checkpoint from;
  int64_t first = 0;
  if (!a.checkpoint.empty()) {
    auto c = DecodeCheckpoint(a.checkpoint, a.job);
    if (!c.ok()) {
      // The coordinator drops the record on this failure and starts the job at 0.
      end.kind = AttemptKind::kFailed;
      end.error = "checkpoint of job " + a.job_id + " unusable: " + c.status().message();
      spdlog::warn("job {} attempt {}: {}", a.job_id, a.attempt, end.error);
      task.reported = true;
      if (Status st = edge.PublishEnd(a.coordinator_id, end); !st.ok())
        spdlog::error("job {} attempt {}: {}", a.job_id, a.attempt, st.message());
      return;
    }
    from = std::move(c).value();
    run.resume = &from;
    first = from.next_episode;
    spdlog::info("job {} attempt {} starts at episode {} (checkpoint)", a.job_id, a.attempt, first);
  }
  std::vector<EpisodeStats> buf;
  buf.reserve(static_cast<size_t>(std::min<int64_t>(opt.chunk_rows, a.job.episodes - first)));
  auto last = Clock::now();
  Status pub;
  // Publishes the buffered rows; with `final` the attempt's end, with `record` the
  // checkpoint at the boundary after them (then even without rows).
  auto flush = [&](const WorkerEdge::Final* final, const std::vector<uint8_t>* record) {
    if ((buf.empty() && !final && !record) || !pub.ok()) return;
    task.reported = true;
    pub = edge.PublishChunk(a, first, buf.data(), buf.size(), final, record);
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
      flush(nullptr, nullptr);
  };
  // checkpoint_every_s 0: no checkpoints at all, not even on a stop.
  if (a.checkpoint_every_s > 0) {
    run.policy = CheckpointPolicy{/*every_episodes=*/0, a.checkpoint_every_s};
    run.checkpoint_on_stop = true;
    run.on_checkpoint = [&](std::vector<uint8_t> record, int64_t next_episode) {
      if (next_episode != first + static_cast<int64_t>(buf.size())) {  // cannot happen
        spdlog::error("job {}: a checkpoint at episode {} does not follow the rows", a.job_id,
                      next_episode);
        return;
      }
      flush(nullptr, &record);
    };
  }
  auto summary = RunJob(a.job, sink, run);
  Status st;
  if (!summary.ok()) {
    end.kind = AttemptKind::kFailed;
    end.episodes = first;
    end.error = summary.status().message();
    task.reported = true;
    st = edge.PublishEnd(a.coordinator_id, end);
  } else if (summary->episodes < a.job.episodes) {
    flush(nullptr, nullptr);
    // The final checkpoint (and the rows before it) must be taken before the report.
    edge.WaitReportsAcked(5.0);
    end.kind = AttemptKind::kInterrupted;
    end.episodes = summary->episodes;
    end.cpu_seconds = summary->cpu_seconds;
    end.digest = summary->digest;
    end.error = "interrupted by the worker";
    task.reported = true;
    st = edge.PublishEnd(a.coordinator_id, end);
  } else {
    const WorkerEdge::Final final{summary->digest, summary->cpu_seconds};
    flush(&final, nullptr);
  }
  if (!pub.ok() || !st.ok())
    spdlog::error("job {} attempt {}: {}", a.job_id, a.attempt, (!pub.ok() ? pub : st).message());
}

}  // namespace dpw
