// The dashboard's shared answer cache: one answer per route and query for every client,
// recomputed at most once a second (summaries) or once every 5 s, or kCostFactor times
// as long as it took to compute if longer (tables), while the DB changes, kept while it
// does not; concurrent requests for an answer being computed wait for it (single
// flight). Pure of HTTP and SQL: the DB is seen through a Probe.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <unordered_map>

namespace dpw::dashboard {

// An answer. Value type.
struct Reply {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
};

// What decides how long an answer stays valid; its route fills it in. Value type.
struct Freshness {
  // A table (results, comparison, curves; also the workers: kTableAge, or kCostFactor
  // times its computing time if longer) rather than a summary (kSummaryAge).
  bool table = false;
  // It depends on more than the DB's contents (ages from now, whether a coordinator's
  // process is alive): recomputed once its age is reached, whatever the DB.
  bool clock = false;
  // For a table: the sweep whose done and failed job counts it is a function of.
  std::string sweep;
};

// The done and failed job counts of a sweep. Value type.
struct DoneCounts {
  int64_t done = -1, failed = -1;
  bool operator==(const DoneCounts& o) const { return done == o.done && failed == o.failed; }
};

// How the cache sees the DB. Each returns nullopt when it cannot tell (then the answer is
// recomputed).
struct Probe {
  // A number that changes whenever the DB's contents may have changed.
  std::function<std::optional<int64_t>()> data_version;
  // The counts of a sweep.
  std::function<std::optional<DoneCounts>(const std::string& sweep)> counts;
};

// An answer computed by a route, with what its freshness depends on. Value type.
struct Computed {
  Reply reply;
  Freshness fresh;
};

// The cache. Thread-safe.
class ReplyCache {
 public:
  using Clock = std::chrono::steady_clock;
  // A summary is served for this long before the DB is looked at again.
  static constexpr std::chrono::milliseconds kSummaryAge{1000};
  // A table likewise; then it is kept while its sweep's done and failed counts are the
  // same.
  static constexpr std::chrono::milliseconds kTableAge{5000};
  // A table that took d to compute is served for at least this many times d (so that
  // recomputing one costs at most 1/kCostFactor of a core however big the sweep, and
  // less often on a busy machine, where computing takes longer).
  static constexpr int kCostFactor = 50;
  // Beyond this many answers, the least recently checked ones are dropped.
  static constexpr size_t kMaxEntries = 256;

  explicit ReplyCache(Probe probe, std::function<Clock::time_point()> now = Clock::now)
      : probe_(std::move(probe)), now_(std::move(now)) {}
  ReplyCache(const ReplyCache&) = delete;
  ReplyCache& operator=(const ReplyCache&) = delete;
  // Joins the refreshing thread (a refresh under way completes first).
  ~ReplyCache();

  // From now on a table past its age is refreshed on a thread of the cache's own, which
  // runs `on_start` first (the server lowers its priority there), while every call gets
  // the answer it replaces until it is done. A refresh holds `owner` (when given: what
  // owns this cache), so that destroying the owner never waits for a refresh that its
  // priority starves: the refresh completes first, then the owner goes. Call before
  // the first Get().
  void RefreshTablesInBackground(std::function<void()> on_start, std::weak_ptr<void> owner = {});
  // Blocks until no refresh is queued or under way (for tests).
  void WaitForRefreshes();
  // Drops the queued refreshes and waits up to `limit` for the one under way (a server
  // stopping: beyond that it completes on its own, holding the owner).
  void StopRefreshing(std::chrono::milliseconds limit);

  // Returns the answer for `key`: the cached one while it is valid (a summary younger
  // than kSummaryAge, a table younger than kTableAge and than kCostFactor times the time
  // its computation took (by the cache's clock); older, one whose DB data version,
  // or for a table its sweep's counts, are unchanged and that does not depend on the
  // clock), else `compute()`'s (a 5xx one is kept kSummaryAge only). While one call
  // computes or checks `key`, the others for `key` wait for its answer; with
  // RefreshTablesInBackground(), a table that has an answer is checked and computed on
  // the refreshing thread (a copy of `compute`), and every call gets the old answer
  // until then.
  Reply Get(const std::string& key, const std::function<Computed()>& compute);

  // The number of times Get() has called a `compute` (for tests and benchmarks).
  int64_t computations() const;
  // The number of calls now waiting for another's answer (for tests).
  int64_t waiting() const;

 private:
  struct Entry {
    std::shared_ptr<const Reply> reply;
    Freshness fresh;
    std::optional<int64_t> data_version;  // when it was computed
    std::optional<DoneCounts> counts;     // of fresh.sweep, read before it was computed
    Clock::time_point checked_at;         // computed, or last found still valid
    Clock::duration cost{};               // how long its computation took
    bool busy = false;                    // a call is computing or checking it
    bool refreshing = false;              // busy on the refreshing thread
  };
  struct Refresh {
    std::string key;
    std::function<Computed()> compute;
  };
  // Checks `old` (entries_[key] before it was marked busy) and, when it must, computes
  // it again; stores and returns the answer, and wakes the waiting calls.
  std::shared_ptr<const Reply> Update(const std::string& key, const Entry& old,
                                      const std::function<Computed()>& compute);
  void RefreshLoop();
  // True when `e` (older than its age) is still valid, given the DB's version now and
  // the sweep's counts now (`*counts_now` is read only when needed).
  bool StillValid(const Entry& e, const std::optional<int64_t>& version_now,
                  std::optional<DoneCounts>* counts_now) const;
  // How long after `checked_at` `e` is served without looking at the DB.
  static Clock::duration Age(const Entry& e);
  void EvictLocked();

  Probe probe_;
  std::function<Clock::time_point()> now_;
  mutable std::mutex mu_;
  std::condition_variable done_;
  std::unordered_map<std::string, Entry> entries_;
  int64_t computations_ = 0;
  int64_t waiting_ = 0;
  std::function<void()> on_refresher_start_;
  std::weak_ptr<void> owner_;
  bool has_owner_ = false;
  // Set when the refresher destroyed this cache (then it touches nothing of it).
  std::shared_ptr<std::atomic<bool>> gone_ = std::make_shared<std::atomic<bool>>(false);
  bool background_ = false;
  std::deque<Refresh> queue_;
  int64_t refreshes_ = 0;  // queued or under way
  bool stop_ = false;
  std::condition_variable queued_;
  std::thread refresher_;
};

}  // namespace dpw::dashboard
