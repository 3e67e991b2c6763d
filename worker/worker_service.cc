#include "worker/worker_service.h"

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <unordered_set>
#include <vector>

#include <spdlog/spdlog.h>

#include "common/rng.h"
#include "common/heartbeat.h"
#include "common/version.h"
#include "worker/dds_edge.h"
#include "worker/job_runner.h"

namespace dpw {
namespace {

using Clock = std::chrono::steady_clock;

// An assignment is acknowledged only if its attempt has reported nothing (a chunk, or its
// end) this long after it arrived: the coordinator takes any report as the
// acknowledgement and resends after 0.3 s, and most jobs end well within this, so they
// cost no acknowledgement message at all.
constexpr auto kAckDelay = std::chrono::milliseconds(100);

// One assigned attempt, shared between the main thread and the slot running it.
struct Task {
  AssignedJob a;
  std::atomic<bool> cancel{false};
  std::atomic<bool> reported{false};  // a chunk or the end was published
  Clock::time_point arrived;
};

// The job queue and the set of running tasks. Thread-safe.
class TaskQueue {
 public:
  void Push(std::shared_ptr<Task> t) {
    {
      std::lock_guard<std::mutex> l(mu_);
      queued_.push_back(std::move(t));
    }
    cv_.notify_one();
  }
  // Blocks for the next task; nullptr once closed.
  std::shared_ptr<Task> Pop() {
    std::unique_lock<std::mutex> l(mu_);
    cv_.wait(l, [&] { return closed_ || !queued_.empty(); });
    if (closed_) return nullptr;
    auto t = queued_.front();
    queued_.pop_front();
    running_[t.get()] = t;
    return t;
  }
  void Finished(Task* t) {
    std::lock_guard<std::mutex> l(mu_);
    running_.erase(t);
    ++done_;
  }
  // Closes the queue; returns the tasks that never started.
  std::deque<std::shared_ptr<Task>> Close() {
    std::lock_guard<std::mutex> l(mu_);
    closed_ = true;
    for (auto& [p, t] : running_) t->cancel = true;
    cv_.notify_all();
    return std::move(queued_);
  }
  // Cancels attempt(s) of `job_id`: running ones stop, queued ones are dropped and
  // returned.
  std::vector<std::shared_ptr<Task>> Cancel(const std::string& job_id) {
    std::lock_guard<std::mutex> l(mu_);
    std::vector<std::shared_ptr<Task>> dropped;
    for (auto& [p, t] : running_)
      if (t->a.job_id == job_id) t->cancel = true;
    for (auto it = queued_.begin(); it != queued_.end();) {
      if ((*it)->a.job_id == job_id) {
        dropped.push_back(*it);
        it = queued_.erase(it);
      } else {
        ++it;
      }
    }
    return dropped;
  }
  void Counts(int64_t* busy, int64_t* queued, uint64_t* done) {
    std::lock_guard<std::mutex> l(mu_);
    *busy = static_cast<int64_t>(running_.size());
    *queued = static_cast<int64_t>(queued_.size());
    *done = done_;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::shared_ptr<Task>> queued_;
  std::map<Task*, std::shared_ptr<Task>> running_;
  uint64_t done_ = 0;
  bool closed_ = false;
};

// The most recent `capacity` keys, for telling a resent assignment from a new one.
class RecentSet {
 public:
  explicit RecentSet(size_t capacity) : capacity_(capacity) {}
  // Adds `key`; returns false if it was already there.
  bool Insert(const std::string& key) {
    if (!set_.insert(key).second) return false;
    order_.push_back(key);
    if (order_.size() > capacity_) {
      set_.erase(order_.front());
      order_.pop_front();
    }
    return true;
  }

 private:
  size_t capacity_;
  std::unordered_set<std::string> set_;
  std::deque<std::string> order_;
};

// Runs one attempt, streaming its rows; reports its end (a success in the last chunk).
void RunAttempt(WorkerEdge& edge, const WorkerOptions& opt, Task& task) {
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
  Status st;
  if (!summary.ok()) {
    task.reported = true;
    st = edge.PublishEnd(a.job_id, a.attempt, a.coordinator_id, AttemptEnd::kFailed, first, 0, 0,
                         summary.status().message());
  } else if (summary->episodes < a.job.episodes) {
    flush(nullptr);
    task.reported = true;
    st = edge.PublishEnd(a.job_id, a.attempt, a.coordinator_id, AttemptEnd::kInterrupted, summary->episodes,
                         summary->cpu_seconds, summary->digest, "interrupted by the worker");
  } else {
    const WorkerEdge::Final final{summary->digest, summary->cpu_seconds};
    flush(&final);
  }
  if (!pub.ok() || !st.ok())
    spdlog::error("job {} attempt {}: {}", a.job_id, a.attempt, (!pub.ok() ? pub : st).message());
}

std::string HostName() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "localhost";
  return buf;
}

}  // namespace

Status ServeWorker(const WorkerOptions& opt, const std::atomic<bool>& stop) {
  const std::string host = HostName();
  // Unique per process start: a restarted worker is a new worker.
  char suffix[9];
  std::snprintf(suffix, sizeof suffix, "%08x",
                static_cast<unsigned>(SplitMix64(static_cast<uint64_t>(
                    Clock::now().time_since_epoch().count() ^ (static_cast<uint64_t>(getpid()) << 32)))));
  const std::string worker_id =
      (opt.name.empty() ? host : opt.name) + ":" + std::to_string(getpid()) + ":" + suffix;
  auto edge_or = WorkerEdge::Create(opt.dds, worker_id);
  if (!edge_or.ok()) return edge_or.status();
  WorkerEdge& edge = **edge_or;

  TaskQueue queue;
  RecentSet seen(1 << 16);
  std::vector<std::thread> slots;
  for (int64_t i = 0; i < opt.slots; ++i) {
    slots.emplace_back([&] {
      while (auto t = queue.Pop()) {
        RunAttempt(edge, opt, *t);
        queue.Finished(t.get());
      }
    });
  }

  WorkerAnnouncement ann;
  ann.worker_id = worker_id;
  ann.host = host;
  ann.version = kDpwVersion;
  ann.pid = getpid();
  ann.slots = opt.slots;
  Status st = edge.PublishStatus(ann);
  spdlog::info("worker {} serving with {} slot(s) in partition {}", worker_id, opt.slots,
               opt.dds.partition);
  bool shutdown = false;
  auto last_status = Clock::now();
  Heartbeat heartbeat(opt.heartbeat);
  bool heartbeat_warned = false;
  std::deque<std::shared_ptr<Task>> unacked;  // in arrival order
  auto ended = [](const std::shared_ptr<Task>& t) { t->reported = true; };
  while (st.ok() && !stop.load() && !shutdown) {
    if (Status hb = heartbeat.Beat(); !hb.ok() && !heartbeat_warned) {
      spdlog::warn("{}", hb.message());
      heartbeat_warned = true;
    }
    std::vector<AssignedJob> jobs;
    std::vector<RejectedJob> rejected;
    std::vector<ControlMessage> controls;
    double timeout = 0.2;
    if (!unacked.empty())
      timeout = std::min(timeout, std::max(0.0, std::chrono::duration<double>(
                                                    unacked.front()->arrived + kAckDelay -
                                                    Clock::now()).count()));
    st = edge.Wait(timeout, &jobs, &rejected, &controls);
    if (!st.ok()) break;
    for (const auto& r : rejected) {
      spdlog::warn("job {} attempt {}: {}", r.job_id, r.attempt, r.error);
      st = edge.PublishEnd(r.job_id, r.attempt, r.coordinator_id, AttemptEnd::kFailed, 0, 0, 0, r.error);
    }
    for (const auto& c : controls) {
      if (c.kind == ControlMessage::Kind::kShutdown) {
        shutdown = true;
      } else {
        for (const auto& t : queue.Cancel(c.job_id)) {
          ended(t);
          edge.PublishEnd(t->a.job_id, t->a.attempt, t->a.coordinator_id, AttemptEnd::kInterrupted, 0, 0, 0, "cancelled");
        }
      }
    }
    for (auto& j : jobs) {
      // Run once; acknowledge a copy seen before at once (the coordinator resends until
      // it hears from the attempt), a new one later unless it has reported by then.
      if (!seen.Insert(j.coordinator_id + "/" + j.job_id + "#" + std::to_string(j.attempt))) {
        st = edge.PublishEnd(j.job_id, j.attempt, j.coordinator_id, AttemptEnd::kAccepted, 0, 0, 0, "");
        continue;
      }
      // A newer attempt of a job this worker holds supersedes the old one.
      for (const auto& t : queue.Cancel(j.job_id)) {
        ended(t);
        edge.PublishEnd(t->a.job_id, t->a.attempt, t->a.coordinator_id, AttemptEnd::kInterrupted, 0, 0, 0, "superseded");
      }
      auto t = std::make_shared<Task>();
      t->a = std::move(j);
      t->arrived = Clock::now();
      unacked.push_back(t);
      queue.Push(std::move(t));
    }
    const auto now = Clock::now();
    while (!unacked.empty() && (unacked.front()->reported || unacked.front()->arrived + kAckDelay <= now)) {
      const auto& t = unacked.front();
      if (!t->reported.load())
        st = edge.PublishEnd(t->a.job_id, t->a.attempt, t->a.coordinator_id, AttemptEnd::kAccepted, 0, 0, 0, "");
      unacked.pop_front();
    }
    int64_t busy, queued;
    uint64_t done;
    queue.Counts(&busy, &queued, &done);
    // Once a second: the coordinator keeps its own account of what each worker holds,
    // and the lease, not this sample, tells it the worker is alive.
    if (Clock::now() - last_status > std::chrono::seconds(1)) {
      ann.busy = busy;
      ann.queued = queued;
      ann.jobs_done = done;
      st = edge.PublishStatus(ann);
      last_status = Clock::now();
    }
  }
  // Stop: running jobs end after their current episode and report interrupted; queued
  // ones are reported interrupted so they are reassigned without a failure. Stopped by a
  // signal, the worker waits for the coordinator to take those reports; told to shut down
  // (the coordinator has made its store final and is leaving) or after a DDS error, it
  // does not wait for readers.
  if (!stop.load()) edge.Stop();
  for (const auto& t : queue.Close())
    edge.PublishEnd(t->a.job_id, t->a.attempt, t->a.coordinator_id, AttemptEnd::kInterrupted, 0, 0, 0, "worker stopping");
  for (auto& th : slots) th.join();
  spdlog::info("worker {} stopped", worker_id);
  return st;
}

}  // namespace dpw
