// The dashboard's JSON API (docs/dashboard.md): every /api/ route, answered from a results
// DB opened read-only for each request. Pure of HTTP: the server passes path and query.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "coordinator/analysis/grid_keys.h"
#include "coordinator/dashboard/reply_cache.h"
#include "coordinator/store/results_reader.h"

namespace dpw::dashboard {

// A request's query parameters (name → value; a repeated name keeps every value).
using Query = std::multimap<std::string, std::string>;

// Returns {"error": message} with HTTP status `status`.
Reply ErrorReply(int status, const std::string& message);

// The API over the DB at `db_path`. Thread-safe: the server calls Handle() from several
// threads. Answers come from one ReplyCache shared by every client (per route and query;
// docs/dashboard.md, "Freshness"); each computation opens its own read-only connection.
class Api {
 public:
  // Returns the key orders of sweeps (from their specs and task schemas), as the CLI's
  // reports take them, so that the API's tables are the CLI's.
  using KeysOf = std::function<SweepKeys(ResultsReader&, const std::vector<std::string>&)>;

  // `now` is the cache's clock (tests pass their own).
  Api(std::string db_path, KeysOf keys_of,
      std::function<ReplyCache::Clock::time_point()> now = ReplyCache::Clock::now);
  Api(const Api&) = delete;
  Api& operator=(const Api&) = delete;

  // Returns the answer to GET `path` (starting "/api/") with `query`: 200 with JSON, 404
  // for an unknown route, sweep or job, 400 naming a query parameter it does not
  // understand or a value out of range, 500 with the store's error; from the shared cache.
  Reply Handle(const std::string& path, const Query& query);
  // Computes the answer afresh, with what its freshness depends on (no cache).
  Computed Compute(const std::string& path, const Query& query);

  // How old the stored curve rows and CPU time in a running sweep's summary may be.
  static constexpr std::chrono::milliseconds kStoredRowsAge{5000};

  // Tables past their age are refreshed on a thread of the cache's own that runs
  // `on_start` first, holding `owner` (ReplyCache::RefreshTablesInBackground). Call
  // before serving.
  void RefreshTablesInBackground(std::function<void()> on_start, std::weak_ptr<void> owner) {
    cache_.RefreshTablesInBackground(std::move(on_start), std::move(owner));
  }

  // Stops refreshing tables, waiting up to `limit` for a refresh under way.
  void StopRefreshing(std::chrono::milliseconds limit) { cache_.StopRefreshing(limit); }

  // The cache's count of computations (for tests and benchmarks).
  int64_t computations() const { return cache_.computations(); }

  // The DB's path.
  const std::string& db_path() const { return db_path_; }

 private:
  SweepKeys Keys(ResultsReader& store, const std::string& sweep) const {
    return keys_of_ ? keys_of_(store, {sweep}) : SweepKeys{};
  }

  std::string db_path_;
  KeysOf keys_of_;
  // The cache's view of the DB: one read-only connection kept open (with no transaction
  // between calls) for PRAGMA data_version, and the job counts read at most once a second.
  std::optional<int64_t> DataVersion();
  std::optional<DoneCounts> Counts(const std::string& sweep);
  std::mutex probe_mu_;
  std::unique_ptr<ResultsReader> probe_store_;
  std::chrono::steady_clock::time_point counts_at_;
  std::map<std::string, DoneCounts> counts_;
  // The progress of `rec` for its summary: all of it (ResultsReader::Progress, which looks
  // up the last curve row of every job) unless the sweep runs and it was read less than
  // kStoredRowsAge ago; then the job counts read now (ProgressOfAll) with the stored
  // rows and CPU time of that last reading.
  StatusOr<SweepProgress> SummaryProgress(ResultsReader& store, const SweepRecord& rec);
  struct FullProgress {
    SweepProgress progress;
    ReplyCache::Clock::time_point at;
  };
  std::function<ReplyCache::Clock::time_point()> now_;
  std::mutex progress_mu_;
  std::map<std::string, FullProgress> full_progress_;
  ReplyCache cache_;
  friend class ApiRoutes;
};

}  // namespace dpw::dashboard
