#include "coordinator/service/progress.h"

#include <cmath>
#include <cstdio>

#include <spdlog/spdlog.h>

#include "common/format_seconds.h"

namespace dpw {

ProgressReporter::ProgressReporter(bool bar, bool quiet, std::chrono::seconds log_every)
    : bar_(bar), quiet_(quiet), log_every_(log_every) {
  start_ = last_draw_ = last_log_ = std::chrono::steady_clock::now();
}

std::string ProgressReporter::Line(const ProgressSnapshot& s, double jps, double eps) const {
  const int64_t left = s.total - s.done - s.failed;
  const double eta = jps > 0 ? static_cast<double>(left) / jps : NAN;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%lld/%lld done, %lld in flight, %lld failed | %lld workers (%lld slots) | "
                "%.0f jobs/s, %.0f episodes/s | ETA %s",
                static_cast<long long>(s.done), static_cast<long long>(s.total),
                static_cast<long long>(s.running + s.queued), static_cast<long long>(s.failed),
                static_cast<long long>(s.workers),
                static_cast<long long>(s.slots), jps, eps,
                left == 0 ? "0:00:00" : FormatClock(eta).c_str());
  return buf;
}

void ProgressReporter::Update(const ProgressSnapshot& s) {
  const auto now = std::chrono::steady_clock::now();
  const double t = std::chrono::duration<double>(now - start_).count();
  window_.push_back({t, s.done, s.episodes});
  while (window_.size() > 2 && window_.front().t < t - 10.0) window_.pop_front();
  const double dt = window_.back().t - window_.front().t;
  const double jps = dt > 0 ? (window_.back().done - window_.front().done) / dt : 0;
  const double eps = dt > 0 ? (window_.back().episodes - window_.front().episodes) / dt : 0;
  if (quiet_) return;
  if (bar_) {
    if (now - last_draw_ < std::chrono::milliseconds(200)) return;
    last_draw_ = now;
    const int width = 30;
    const int filled = s.total > 0 ? static_cast<int>(width * (s.done + s.failed) / s.total) : 0;
    std::string bar(static_cast<size_t>(filled), '#');
    bar.resize(width, '-');
    std::fprintf(stderr, "\r\033[K[%s] %s", bar.c_str(), Line(s, jps, eps).c_str());
    std::fflush(stderr);
    drawn_ = true;
  } else if (now - last_log_ >= log_every_) {
    last_log_ = now;
    spdlog::info("{}", Line(s, jps, eps));
  }
}

void ProgressReporter::Finish() {
  if (drawn_) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    drawn_ = false;
  }
}

}  // namespace dpw
