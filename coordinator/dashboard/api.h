// The dashboard's JSON API (docs/dashboard.md): every /api/ route, answered from a results
// DB opened read-only for each request. Pure of HTTP: the server passes path and query.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "coordinator/analysis/grid_keys.h"
#include "coordinator/store/results_store.h"

namespace dpw::dashboard {

// A request's query parameters (name → value; a repeated name keeps every value).
using Query = std::multimap<std::string, std::string>;

// An answer. Value type.
struct Reply {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
};

// Returns {"error": message} with HTTP status `status`.
Reply ErrorReply(int status, const std::string& message);

// The API over the DB at `db_path`. Thread-safe: the server calls Handle() from several
// threads; each call opens its own read-only connection. Curves, the costly answer, are
// cached per sweep and metric while the sweep's done and failed counts stay the same.
class Api {
 public:
  // Returns the key orders of sweeps (from their specs and task schemas), as the CLI's
  // reports take them, so that the API's tables are the CLI's.
  using KeysOf = std::function<SweepKeys(ResultsStore&, const std::vector<std::string>&)>;

  Api(std::string db_path, KeysOf keys_of)
      : db_path_(std::move(db_path)), keys_of_(std::move(keys_of)) {}
  Api(const Api&) = delete;
  Api& operator=(const Api&) = delete;

  // Returns the answer to GET `path` (starting "/api/") with `query`: 200 with JSON, 404
  // for an unknown route, sweep or job, 400 naming a query parameter it does not
  // understand or a value out of range, 500 with the store's error.
  Reply Handle(const std::string& path, const Query& query);

  // The DB's path.
  const std::string& db_path() const { return db_path_; }

 private:
  struct CachedCurves {
    int64_t done = -1, failed = -1;
    std::string state;
    std::chrono::steady_clock::time_point at;
    std::string body;
  };
  SweepKeys Keys(ResultsStore& store, const std::string& sweep) const {
    return keys_of_ ? keys_of_(store, {sweep}) : SweepKeys{};
  }

  std::string db_path_;
  KeysOf keys_of_;
  std::mutex mu_;
  std::map<std::string, CachedCurves> curves_;  // "sweep\nmetric" → answer
  friend class ApiRoutes;
};

}  // namespace dpw::dashboard
