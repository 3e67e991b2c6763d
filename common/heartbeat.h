// A heartbeat file: a long-running process touches it from its event loop, so that a
// container health check (docker/healthcheck.sh) can tell a live loop from a hung one.
#pragma once

#include <chrono>
#include <string>

#include "common/status.h"

namespace dpw {

// Touches one file (creating it) at most once per `interval`. An empty path does
// nothing. Not thread-safe; not copyable.
class Heartbeat {
 public:
  // Beats into `path` (empty: never) at most once per `interval`.
  explicit Heartbeat(std::string path,
                     std::chrono::milliseconds interval = std::chrono::milliseconds(1000));
  Heartbeat(const Heartbeat&) = delete;
  Heartbeat& operator=(const Heartbeat&) = delete;

  // Touches the file now unless it was touched less than `interval` ago. Returns an I/O
  // error (once per failing beat) when the file cannot be created or touched.
  Status Beat();

 private:
  std::string path_;
  std::chrono::milliseconds interval_;
  std::chrono::steady_clock::time_point last_{};
  bool beaten_ = false;
};

}  // namespace dpw
