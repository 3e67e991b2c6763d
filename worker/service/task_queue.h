// The worker's assigned attempts: a queue waiting for slots and the set running, shared
// between the serving loop and the slot threads; and a bounded memory of recent keys.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_set>
#include <vector>

#include "worker/service/dds_edge.h"

namespace dpw {

// One assigned attempt, shared between the serving loop and the slot running it.
struct Task {
  AssignedJob a;
  std::atomic<bool> cancel{false};
  std::atomic<bool> reported{false};  // a chunk or the end was published
};

// The queue of tasks waiting for a slot and the set of running ones. Thread-safe.
class TaskQueue {
 public:
  // Appends `t`; a slot takes it.
  void Push(std::shared_ptr<Task> t);
  // Blocks for the next task, then counts it running; nullptr once closed.
  std::shared_ptr<Task> Pop();
  // Task `t` (from Pop) has ended.
  void Finished(Task* t);
  // Closes the queue and asks running tasks to stop; returns the tasks that never started.
  std::deque<std::shared_ptr<Task>> Close();
  // Cancels the attempts of `job_id` assigned by participant `origin`: running ones are
  // asked to stop, queued ones are dropped and returned.
  std::vector<std::shared_ptr<Task>> Cancel(const std::string& job_id, const std::string& origin);
  // Returns the running and queued counts and the tasks finished so far.
  void Counts(int64_t* busy, int64_t* queued, uint64_t* done);

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::shared_ptr<Task>> queued_;
  std::map<Task*, std::shared_ptr<Task>> running_;
  uint64_t done_ = 0;
  bool closed_ = false;
};

// The most recent `capacity` keys, for telling a resent assignment from a new one. Not
// thread-safe.
class RecentSet {
 public:
  // Creates an empty set that remembers `capacity` keys.
  explicit RecentSet(size_t capacity) : capacity_(capacity) {}
  // Adds `key`; returns false if it was already there.
  bool Insert(const std::string& key);

 private:
  size_t capacity_;
  std::unordered_set<std::string> set_;
  std::deque<std::string> order_;
};

}  // namespace dpw
