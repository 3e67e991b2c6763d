#include "worker/service/run_attempt.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "worker/job/checkpoint.h"
#include "worker/job/job_runner.h"

namespace dpw {

namespace {

using Clock = std::chrono::steady_clock;

// An attempt's rows on their way out as curve chunks, from episode `first` on. One per
// attempt, on its slot thread.
class ChunkStream {
 public:
  ChunkStream(WorkerEdge& edge, const WorkerOptions& opt, Task& task, int64_t first)
      : edge_(edge), opt_(opt), task_(task), first_(first), last_(Clock::now()) {
    buf_.reserve(
        static_cast<size_t>(std::min<int64_t>(opt.chunk_rows, task.a.job.episodes - first)));
  }

  // Publishes the buffered rows; with `final` the attempt's end, with `record` the
  // checkpoint at the boundary after them (then even without rows).
  void Flush(const WorkerEdge::Final* final, const std::vector<uint8_t>* record) {
    if ((buf_.empty() && !final && !record) || !pub_.ok()) return;
    task_.reported = true;
    pub_ = edge_.PublishChunk(task_.a, first_, buf_.data(), buf_.size(), final, record);
    first_ += static_cast<int64_t>(buf_.size());
    buf_.clear();
    last_ = Clock::now();
  }

  // Buffers row `e`, publishing every chunk_rows rows or chunk_interval_s.
  void Add(const EpisodeStats& e) {
    buf_.push_back(e);
    // Keep the tail for the final chunk: a one-chunk job is one message.
    if (e.episode + 1 == task_.a.job.episodes) return;
    if (static_cast<int64_t>(buf_.size()) >= opt_.chunk_rows ||
        std::chrono::duration<double>(Clock::now() - last_).count() >= opt_.chunk_interval_s)
      Flush(nullptr, nullptr);
  }

  // Publishes checkpoint `record` (resuming at `next_episode`) with the rows before it.
  void AddCheckpoint(const std::vector<uint8_t>& record, int64_t next_episode) {
    if (next_episode != first_ + static_cast<int64_t>(buf_.size())) {  // cannot happen
      spdlog::error("job {}: a checkpoint at episode {} does not follow the rows", task_.a.job_id,
                    next_episode);
      return;
    }
    Flush(nullptr, &record);
  }

  // Returns the first episode not published yet.
  int64_t first() const { return first_; }
  // Returns the first publishing error (ok when none).
  const Status& status() const { return pub_; }

 private:
  WorkerEdge& edge_;
  const WorkerOptions& opt_;
  Task& task_;
  int64_t first_;
  Clock::time_point last_;
  std::vector<EpisodeStats> buf_;
  Status pub_;
};

// Decodes the attempt's checkpoint into *from. Returns false after reporting the attempt
// failed when it is unusable (the coordinator then drops the record and starts at 0).
bool DecodeResume(WorkerEdge& edge, Task& task, AttemptReport* end, Checkpoint* from) {
  const AssignedJob& a = task.a;
  auto c = DecodeCheckpoint(a.checkpoint, a.job);
  if (!c.ok()) {
    end->kind = AttemptKind::kFailed;
    end->error = "checkpoint of job " + a.job_id + " unusable: " + c.status().message();
    spdlog::warn("job {} attempt {}: {}", a.job_id, a.attempt, end->error);
    task.reported = true;
    if (Status st = edge.PublishEnd(a.coordinator_id, *end); !st.ok())
      spdlog::error("job {} attempt {}: {}", a.job_id, a.attempt, st.message());
    return false;
  }
  *from = std::move(c).value();
  spdlog::info("job {} attempt {} starts at episode {} (checkpoint)", a.job_id, a.attempt,
               from->next_episode);
  return true;
}

// Reports the end of the attempt that ran to `summary`: failed, interrupted (after its
// last rows and checkpoint are acknowledged) or done (the final chunk). Returns the
// error of publishing the report.
Status ReportEnd(WorkerEdge& edge, Task& task, const StatusOr<JobSummary>& summary,
                 ChunkStream& stream, AttemptReport* end) {
  const AssignedJob& a = task.a;
  if (!summary.ok()) {
    end->kind = AttemptKind::kFailed;
    end->episodes = stream.first();
    end->error = summary.status().message();
    task.reported = true;
    return edge.PublishEnd(a.coordinator_id, *end);
  }
  if (summary->episodes < a.job.episodes) {
    stream.Flush(nullptr, nullptr);
    // The final checkpoint (and the rows before it) must be taken before the report.
    edge.WaitReportsAcked(5.0);
    end->kind = AttemptKind::kInterrupted;
    end->episodes = summary->episodes;
    end->cpu_seconds = summary->cpu_seconds;
    end->digest = summary->digest;
    end->error = "interrupted by the worker";
    task.reported = true;
    return edge.PublishEnd(a.coordinator_id, *end);
  }
  const WorkerEdge::Final final{summary->digest, summary->cpu_seconds};
  stream.Flush(&final, nullptr);
  return Status::Ok();
}

}  // namespace

void RunAttempt(WorkerEdge& edge, const WorkerOptions& opt, Task& task) {
  const AssignedJob& a = task.a;
  AttemptReport end;
  end.job_id = a.job_id;
  end.attempt = a.attempt;
  RunJobOptions run;
  run.stop = &task.cancel;
  Checkpoint from;
  if (!a.checkpoint.empty()) {
    if (!DecodeResume(edge, task, &end, &from)) return;
    run.resume = &from;
  }
  ChunkStream stream(edge, opt, task, run.resume != nullptr ? from.next_episode : 0);
  auto sink = [&](const EpisodeStats& e) { stream.Add(e); };
  // checkpoint_every_s 0: no checkpoints at all, not even on a stop.
  if (a.checkpoint_every_s > 0) {
    run.policy = CheckpointPolicy{/*every_episodes=*/0, a.checkpoint_every_s};
    run.checkpoint_on_stop = true;
    run.on_checkpoint = [&](std::vector<uint8_t> record, int64_t next_episode) {
      stream.AddCheckpoint(record, next_episode);
    };
  }
  auto summary = RunJob(a.job, sink, run);
  const Status st = ReportEnd(edge, task, summary, stream, &end);
  const Status& pub = stream.status();
  if (!pub.ok() || !st.ok())
    spdlog::error("job {} attempt {}: {}", a.job_id, a.attempt, (!pub.ok() ? pub : st).message());
}

}  // namespace dpw
