#include "coordinator/dashboard/reply_cache.h"

#include <algorithm>
#include <exception>
#include <utility>
#include <vector>

namespace dpw::dashboard {

int64_t ReplyCache::computations() const {
  std::lock_guard<std::mutex> lock(mu_);
  return computations_;
}

int64_t ReplyCache::waiting() const {
  std::lock_guard<std::mutex> lock(mu_);
  return waiting_;
}

ReplyCache::Clock::duration ReplyCache::Age(const Entry& e) {
  if (!e.fresh.table) return kSummaryAge;
  return std::max<Clock::duration>(kTableAge, e.cost * kCostFactor);
}

bool ReplyCache::StillValid(const Entry& e, const std::optional<int64_t>& version_now,
                            std::optional<DoneCounts>* counts_now) const {
  if (!e.reply || e.fresh.clock) return false;
  if (e.data_version && version_now && *e.data_version == *version_now) return true;
  if (!e.fresh.table || !e.counts) return false;
  if (!*counts_now) *counts_now = probe_.counts ? probe_.counts(e.fresh.sweep) : std::nullopt;
  return *counts_now && **counts_now == *e.counts;
}

ReplyCache::~ReplyCache() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  queued_.notify_all();
  if (!refresher_.joinable()) return;
  if (refresher_.get_id() == std::this_thread::get_id()) {
    // The refresher let go of the last hold on the owner: it ends without touching this.
    *gone_ = true;
    refresher_.detach();
  } else {
    refresher_.join();
  }
}

void ReplyCache::RefreshTablesInBackground(std::function<void()> on_start,
                                           std::weak_ptr<void> owner) {
  std::lock_guard<std::mutex> lock(mu_);
  on_refresher_start_ = std::move(on_start);
  owner_ = std::move(owner);
  has_owner_ = !owner_.expired();
  background_ = true;
}

void ReplyCache::WaitForRefreshes() {
  std::unique_lock<std::mutex> lock(mu_);
  done_.wait(lock, [this] { return refreshes_ == 0; });
}

void ReplyCache::StopRefreshing(std::chrono::milliseconds limit) {
  std::unique_lock<std::mutex> lock(mu_);
  stop_ = true;
  refreshes_ -= static_cast<int64_t>(queue_.size());
  queue_.clear();
  queued_.notify_all();
  done_.wait_for(lock, limit, [this] { return refreshes_ == 0; });
}

void ReplyCache::RefreshLoop() {
  if (on_refresher_start_) on_refresher_start_();
  const std::shared_ptr<std::atomic<bool>> gone = gone_;
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    queued_.wait(lock, [this] { return stop_ || !queue_.empty(); });
    if (stop_) return;
    // Held while refreshing: a starved refresh delays no one's destruction of the owner.
    std::shared_ptr<void> hold;
    if (has_owner_ && !(hold = owner_.lock())) return;
    Refresh r = std::move(queue_.front());
    queue_.pop_front();
    const Entry old = entries_[r.key];
    lock.unlock();
    Update(r.key, old, r.compute);
    lock.lock();
    --refreshes_;
    lock.unlock();
    done_.notify_all();
    r.compute = nullptr;
    hold.reset();  // may destroy the owner, and this cache with it
    if (*gone) return;
    lock.lock();
  }
}

Reply ReplyCache::Get(const std::string& key, const std::function<Computed()>& compute) {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    Entry& e = entries_[key];
    if (e.reply && (e.refreshing || (!e.busy && now_() - e.checked_at < Age(e)))) return *e.reply;
    if (!e.busy) break;
    ++waiting_;
    done_.wait(lock);
    --waiting_;
  }
  // This call checks the entry and, when it must, computes it; the others wait.
  Entry& e = entries_[key];  // references into an unordered_map survive rehashing
  e.busy = true;
  const Entry old = e;
  if (background_ && !stop_ && old.reply && old.fresh.table && old.reply->status < 500) {
    // The refreshing thread checks it; meanwhile every call gets the answer it had.
    e.refreshing = true;
    queue_.push_back({key, compute});
    ++refreshes_;
    if (!refresher_.joinable()) refresher_ = std::thread([this] { RefreshLoop(); });
    lock.unlock();
    queued_.notify_one();
    return *old.reply;
  }
  lock.unlock();
  return *Update(key, old, compute);
}

std::shared_ptr<const Reply> ReplyCache::Update(const std::string& key, const Entry& old,
                                                const std::function<Computed()>& compute) {
  std::optional<int64_t> version = probe_.data_version ? probe_.data_version() : std::nullopt;
  std::optional<DoneCounts> counts;
  std::shared_ptr<const Reply> answer;
  Freshness fresh;
  Clock::duration cost{};
  bool keep = false;
  if (old.reply && StillValid(old, version, &counts)) {
    answer = old.reply;
    keep = true;
  } else {
    // The counts are read before computing, so that a job ending meanwhile makes the
    // next check recompute.
    Computed c;
    try {
      if (!counts && probe_.counts && !old.fresh.sweep.empty())
        counts = probe_.counts(old.fresh.sweep);
      const Clock::time_point started = now_();
      c = compute();
      cost = now_() - started;
    } catch (const std::exception&) {
      c.reply = {500, "application/json", std::string("{\"error\": \"internal error\"}\n")};
    }
    fresh = c.fresh;
    if (fresh.table && fresh.sweep != old.fresh.sweep) counts.reset();  // not the sweep read
    answer = std::make_shared<const Reply>(std::move(c.reply));
  }

  std::unique_lock<std::mutex> lock(mu_);
  Entry& f = entries_[key];
  f.busy = false;
  f.refreshing = false;
  if (keep) {
    f.checked_at = now_();
    f.data_version = version;
    if (counts) f.counts = counts;
  } else {
    ++computations_;
    // A server error (a damaged or busy DB) is served to the calls waiting now and for
    // kSummaryAge, then computed again.
    if (answer->status >= 500) fresh = Freshness{false, true, ""};
    f.reply = answer;
    f.fresh = fresh;
    f.data_version = version;
    f.counts = counts;
    f.cost = cost;
    f.checked_at = now_();
  }
  EvictLocked();
  lock.unlock();
  done_.notify_all();
  return answer;
}

void ReplyCache::EvictLocked() {
  if (entries_.size() <= kMaxEntries) return;
  std::vector<std::pair<Clock::time_point, std::string>> idle;
  for (const auto& [k, e] : entries_)
    if (!e.busy) idle.emplace_back(e.checked_at, k);
  std::sort(idle.begin(), idle.end());
  for (size_t i = 0; i < idle.size() && entries_.size() > kMaxEntries / 2; ++i)
    entries_.erase(idle[i].second);
}

}  // namespace dpw::dashboard
