#include "worker/service/task_queue.h"

namespace dpw {

void TaskQueue::Push(std::shared_ptr<Task> t) {
  {
    std::lock_guard<std::mutex> l(mu_);
    queued_.push_back(std::move(t));
  }
  cv_.notify_one();
}

std::shared_ptr<Task> TaskQueue::Pop() {
  std::unique_lock<std::mutex> l(mu_);
  cv_.wait(l, [&] { return closed_ || !queued_.empty(); });
  if (closed_) return nullptr;
  auto t = queued_.front();
  queued_.pop_front();
  running_[t.get()] = t;
  return t;
}

void TaskQueue::Finished(Task* t) {
  std::lock_guard<std::mutex> l(mu_);
  running_.erase(t);
  ++done_;
}

std::deque<std::shared_ptr<Task>> TaskQueue::Close() {
  std::lock_guard<std::mutex> l(mu_);
  closed_ = true;
  for (auto& [p, t] : running_) t->cancel = true;
  cv_.notify_all();
  return std::move(queued_);
}

std::vector<std::shared_ptr<Task>> TaskQueue::Cancel(const std::string& job_id,
                                                     const std::string& origin) {
  std::lock_guard<std::mutex> l(mu_);
  std::vector<std::shared_ptr<Task>> dropped;
  for (auto& [p, t] : running_)
    if (t->a.job_id == job_id && t->a.origin == origin) t->cancel = true;
  for (auto it = queued_.begin(); it != queued_.end();) {
    if ((*it)->a.job_id == job_id && (*it)->a.origin == origin) {
      dropped.push_back(*it);
      it = queued_.erase(it);
    } else {
      ++it;
    }
  }
  return dropped;
}

void TaskQueue::Counts(int64_t* busy, int64_t* queued, uint64_t* done) {
  std::lock_guard<std::mutex> l(mu_);
  *busy = static_cast<int64_t>(running_.size());
  *queued = static_cast<int64_t>(queued_.size());
  *done = done_;
}

bool RecentSet::Insert(const std::string& key) {
  if (!set_.insert(key).second) return false;
  order_.push_back(key);
  if (order_.size() > capacity_) {
    set_.erase(order_.front());
    order_.pop_front();
  }
  return true;
}

}  // namespace dpw
