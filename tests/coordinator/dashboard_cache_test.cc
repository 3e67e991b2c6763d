// ReplyCache: how long answers are kept (summaries, tables, costly tables, answers that
// depend on the clock, server errors), single flight under concurrent identical requests, eviction.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "coordinator/dashboard/reply_cache.h"

namespace dpw::dashboard {
namespace {

using std::chrono::milliseconds;

// A fake DB and clock the cache sees through its Probe.
struct World {
  ReplyCache::Clock::time_point t{};
  int64_t version = 1;
  DoneCounts counts{0, 0};
  int count_reads = 0;
  ReplyCache cache{Probe{[this] { return std::optional<int64_t>(version); },
                         [this](const std::string& sweep) -> std::optional<DoneCounts> {
                           ++count_reads;
                           if (sweep != "s") return std::nullopt;
                           return counts;
                         }},
                   [this] { return t; }};
  int computed = 0;
  // How long a computation takes by the fake clock.
  milliseconds compute_time{0};
  // Gets `key`, computing "answer N" (N counts the computations) with `fresh`.
  std::string Get(const std::string& key, Freshness fresh = {}, int status = 200) {
    return cache
        .Get(key,
             [&] {
               t += compute_time;
               Computed c;
               c.reply.status = status;
               c.reply.body = "answer " + std::to_string(++computed);
               c.fresh = fresh;
               return c;
             })
        .body;
  }
};

Freshness Table() { return Freshness{true, false, "s"}; }
Freshness ClockBound() { return Freshness{false, true, ""}; }

TEST(DashboardCacheTest, SummaryKeptASecondThenWhileTheDbIsUnchanged) {
  World w;
  EXPECT_EQ(w.Get("a"), "answer 1");
  w.version = 2;
  w.t += milliseconds(999);
  EXPECT_EQ(w.Get("a"), "answer 1") << "younger than a second: not even the DB is looked at";
  w.t += milliseconds(1);
  EXPECT_EQ(w.Get("a"), "answer 2") << "a second old and the DB changed";
  w.t += milliseconds(5000);
  EXPECT_EQ(w.Get("a"), "answer 2") << "the DB did not change since";
  EXPECT_EQ(w.Get("b"), "answer 3") << "another key, another answer";
  EXPECT_EQ(w.cache.computations(), 3);
}

TEST(DashboardCacheTest, ClockBoundAnswersLastASecondWhateverTheDb) {
  World w;
  EXPECT_EQ(w.Get("a", ClockBound()), "answer 1");
  w.t += milliseconds(500);
  EXPECT_EQ(w.Get("a", ClockBound()), "answer 1");
  w.t += milliseconds(500);
  EXPECT_EQ(w.Get("a", ClockBound()), "answer 2") << "unchanged DB, but ages and liveness move";
}

TEST(DashboardCacheTest, TablesLastFiveSecondsThenWhileTheCountsAreTheSame) {
  World w;
  EXPECT_EQ(w.Get("t", Table()), "answer 1");
  w.version = 2;
  w.counts = {3, 0};
  w.t += milliseconds(4999);
  EXPECT_EQ(w.Get("t", Table()), "answer 1") << "younger than 5 s, however the counts moved";
  w.t += milliseconds(1);
  // The first answer was computed before its sweep was known: no counts to compare.
  EXPECT_EQ(w.Get("t", Table()), "answer 2");
  w.version = 3;  // rows of running jobs arrive; no job ends
  w.t += milliseconds(5000);
  EXPECT_EQ(w.Get("t", Table()), "answer 2") << "the DB changed but not the sweep's counts";
  w.counts = {4, 0};
  w.version = 4;
  w.t += milliseconds(2000);
  EXPECT_EQ(w.Get("t", Table()), "answer 2") << "a job ended, but the answer was checked 2 s ago";
  w.t += milliseconds(3000);
  EXPECT_EQ(w.Get("t", Table()), "answer 3") << "a job ended";
  w.counts = {4, 1};
  w.t += milliseconds(5000);
  w.version = 5;
  EXPECT_EQ(w.Get("t", Table()), "answer 4") << "a job failed";
  w.t += milliseconds(60000);
  EXPECT_EQ(w.Get("t", Table()), "answer 4") << "the sweep is over: kept while the DB is the same";
}

TEST(DashboardCacheTest, ACostlyTableIsKeptFiftyTimesAsLongAsItTookToCompute) {
  static_assert(ReplyCache::kCostFactor == 50);
  World w;
  w.compute_time = milliseconds(200);  // 50 × 200 ms = 10 s
  EXPECT_EQ(w.Get("t", Table()), "answer 1");
  w.counts = {1, 0};
  w.version = 2;
  w.t += milliseconds(9999);
  EXPECT_EQ(w.Get("t", Table()), "answer 1") << "younger than 50 times its 200 ms";
  w.t += milliseconds(1);
  EXPECT_EQ(w.Get("t", Table()), "answer 2");
  w.compute_time = milliseconds(20);  // 50 × 20 ms = 1 s: the table's 5 s rule
  w.counts = {2, 0};
  w.version = 3;
  w.t += milliseconds(9999);
  EXPECT_EQ(w.Get("t", Table()), "answer 2") << "its own computation took 200 ms";
  w.t += milliseconds(1);
  EXPECT_EQ(w.Get("t", Table()), "answer 3");
  w.counts = {3, 0};
  w.version = 4;
  w.t += milliseconds(4999);
  EXPECT_EQ(w.Get("t", Table()), "answer 3");
  w.t += milliseconds(1);
  EXPECT_EQ(w.Get("t", Table()), "answer 4") << "5 s, the least age of a table";
}

TEST(DashboardCacheTest, ACostlySummaryIsStillKeptASecondOnly) {
  World w;
  w.compute_time = milliseconds(400);
  EXPECT_EQ(w.Get("s"), "answer 1");
  w.version = 2;
  w.t += milliseconds(1000);
  EXPECT_EQ(w.Get("s"), "answer 2") << "live progress: once a second, whatever it costs";
  w.t += milliseconds(1000);
  w.compute_time = milliseconds(0);
  EXPECT_EQ(w.Get("c", Freshness{true, true, ""}), "answer 3");
  w.t += milliseconds(4999);
  EXPECT_EQ(w.Get("c", Freshness{true, true, ""}), "answer 3") << "the workers: a table's age";
  w.t += milliseconds(1);
  EXPECT_EQ(w.Get("c", Freshness{true, true, ""}), "answer 4") << "then its clock moved";
}

// A table computation that, once closed, blocks the thread computing it until opened.
struct GatedTable {
  std::atomic<bool> open{true}, entered{false};
  // Blocks the next computations until Open().
  void Close() {
    open = false;
    entered = false;
  }
  void Open() { open = true; }
  // Waits up to 30 s for a computation to start; returns whether one did.
  bool WaitUntilEntered() const {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!entered && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
    return entered;
  }
  // A computation of a table answering `body`.
  std::function<Computed()> Table(const std::string& body) {
    return [this, body] {
      entered = true;
      while (!open) std::this_thread::yield();
      Computed c;
      c.reply.body = body;
      c.fresh = dashboard::Table();
      return c;
    };
  }
};

TEST(DashboardCacheTest, InTheBackgroundAStaleTableIsServedUntilItsRefreshIsDone) {
  World w;
  std::atomic<int> threads_started{0};
  w.cache.RefreshTablesInBackground([&] { threads_started++; });
  GatedTable gate;
  EXPECT_EQ(w.cache.Get("t", gate.Table("1")).body, "1") << "no answer yet: computed in the call";
  EXPECT_EQ(threads_started.load(), 0);
  w.counts = {1, 0};
  w.version = 2;
  w.t += milliseconds(5000);
  gate.Close();
  EXPECT_EQ(w.cache.Get("t", gate.Table("2")).body, "1") << "past its age: refreshed elsewhere";
  ASSERT_TRUE(gate.WaitUntilEntered());
  EXPECT_EQ(w.cache.Get("t", gate.Table("3")).body, "1") << "while it is refreshed, no call waits";
  EXPECT_EQ(w.cache.waiting(), 0);
  gate.Open();
  w.cache.WaitForRefreshes();
  EXPECT_EQ(w.cache.Get("t", gate.Table("4")).body, "2");
  EXPECT_EQ(threads_started.load(), 1);
  EXPECT_EQ(w.cache.computations(), 2);
  // A summary is computed in the call, as before.
  EXPECT_EQ(w.Get("s"), "answer 1");
  w.version = 3;
  w.t += milliseconds(1000);
  EXPECT_EQ(w.Get("s"), "answer 2");
}

TEST(DashboardCacheTest, DroppingTheOwnerNeverWaitsForARefresh) {
  std::atomic<bool> destroyed{false};
  GatedTable gate;
  struct Owner {
    std::atomic<bool>* destroyed = nullptr;
    World w;
    ~Owner() { *destroyed = true; }
  };
  auto owner = std::make_shared<Owner>();
  owner->destroyed = &destroyed;
  owner->w.cache.RefreshTablesInBackground(nullptr, owner);
  EXPECT_EQ(owner->w.cache.Get("t", gate.Table("1")).body, "1");
  gate.Close();
  owner->w.version = 2;
  owner->w.t += milliseconds(5000);
  EXPECT_EQ(owner->w.cache.Get("t", gate.Table("2")).body, "1");
  ASSERT_TRUE(gate.WaitUntilEntered());
  owner.reset();  // returns at once: the refresh holds the owner
  EXPECT_FALSE(destroyed) << "the refresh under way holds it";
  gate.Open();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!destroyed && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
  EXPECT_TRUE(destroyed) << "the refresh done, the owner went with its last hold";
}

TEST(DashboardCacheTest, StoppingWaitsForARefreshOnlySoLong) {
  World w;
  w.cache.RefreshTablesInBackground(nullptr);
  GatedTable gate;
  EXPECT_EQ(w.cache.Get("t", gate.Table("1")).body, "1");
  gate.Close();
  w.version = 2;
  w.t += milliseconds(5000);
  EXPECT_EQ(w.cache.Get("t", gate.Table("2")).body, "1");
  ASSERT_TRUE(gate.WaitUntilEntered());
  w.cache.StopRefreshing(milliseconds(10));  // returns though the refresh is stuck
  EXPECT_EQ(w.Get("u", Table()), "answer 1") << "stopped: a new table is computed in the call";
  gate.Open();
  w.cache.WaitForRefreshes();
  EXPECT_EQ(w.cache.Get("t", gate.Table("4")).body, "2") << "the refresh under way completed";
}

TEST(DashboardCacheTest, ServerErrorsAreKeptASecondOnly) {
  World w;
  EXPECT_EQ(w.Get("e", {}, 500), "answer 1");
  w.t += milliseconds(999);
  EXPECT_EQ(w.Get("e", {}, 500), "answer 1");
  w.t += milliseconds(1);
  EXPECT_EQ(w.Get("e", {}, 200), "answer 2") << "computed again though the DB is the same";
}

TEST(DashboardCacheTest, ConcurrentIdenticalRequestsComputeOnce) {
  World w;
  std::atomic<bool> release{false}, entered{false};
  std::atomic<int> computed{0};
  auto slow = [&] {
    computed++;
    entered = true;
    while (!release) std::this_thread::yield();
    Computed c;
    c.reply.body = "slow";
    return c;
  };
  constexpr int kClients = 20;
  std::vector<std::string> got(kClients);
  std::vector<std::thread> threads;
  threads.emplace_back([&] { got[0] = w.cache.Get("k", slow).body; });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!entered && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
  ASSERT_TRUE(entered);
  for (int i = 1; i < kClients; ++i)
    threads.emplace_back([&, i] { got[static_cast<size_t>(i)] = w.cache.Get("k", slow).body; });
  while (w.cache.waiting() < kClients - 1 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::yield();
  EXPECT_EQ(w.cache.waiting(), kClients - 1);
  release = true;
  for (auto& t : threads) t.join();
  EXPECT_EQ(computed.load(), 1);
  for (const auto& g : got) EXPECT_EQ(g, "slow");
  EXPECT_EQ(w.cache.waiting(), 0);
}

TEST(DashboardCacheTest, ManyKeysEvictTheLeastRecentlyChecked) {
  World w;
  EXPECT_EQ(w.Get("first"), "answer 1");
  for (size_t i = 0; i < ReplyCache::kMaxEntries; ++i) {
    w.t += milliseconds(1);
    w.Get("k" + std::to_string(i));
  }
  w.t += milliseconds(1);
  const int before = w.computed;
  w.Get("first");
  EXPECT_EQ(w.computed, before + 1) << "the oldest answer was dropped";
}

}  // namespace
}  // namespace dpw::dashboard
