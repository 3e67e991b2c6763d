// The dashboard's JSON API (docs/dashboard.md): every /api/ route, answered from a results
// DB opened read-only for each request. Pure of HTTP: the server passes path and query.
#pragma once

#include <chrono>
#include <map>
#include <mutex>
#include <string>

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
  explicit Api(std::string db_path) : db_path_(std::move(db_path)) {}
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
  std::string db_path_;
  std::mutex mu_;
  std::map<std::string, CachedCurves> curves_;  // "sweep\nmetric" → answer
  friend class ApiRoutes;
};

}  // namespace dpw::dashboard
