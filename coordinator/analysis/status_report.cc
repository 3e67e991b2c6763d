#include "coordinator/analysis/status_report.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "common/format_seconds.h"
#include "coordinator/analysis/text_format.h"

namespace dpw {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// True unless no process `pid` exists on this host.
bool PidAlive(int64_t pid) { return !(kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH); }

std::string ThisHost() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) return "";
  return host;
}

// Returns "3.2 jobs/s", or "4.5 jobs/min" below one a second.
std::string RateText(double jobs_per_s) {
  char buf[48];
  if (jobs_per_s >= 1.0 || jobs_per_s == 0.0)
    std::snprintf(buf, sizeof buf, "%.1f jobs/s", jobs_per_s);
  else
    std::snprintf(buf, sizeof buf, "%.1f jobs/min", jobs_per_s * 60.0);
  return buf;
}

}  // namespace

std::string IndentedLines(const std::string& text, const std::string& indent) {
  std::string out;
  for (const char c : text) {
    out += c;
    if (c == '\n') out += indent;
  }
  return out;
}

std::string AgeText(double seconds) {
  const double s = std::max(0.0, seconds);
  char buf[32];
  if (s < 120)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 120 * 60)
    std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else if (s < 48 * 3600)
    std::snprintf(buf, sizeof buf, "%.0f h", s / 3600);
  else
    std::snprintf(buf, sizeof buf, "%.0f days", s / 86400);
  return buf;
}

std::string CoordinatorGoneState(const SweepRecord& sweep, const std::string& this_host,
                                 bool (*pid_alive)(int64_t pid)) {
  if (sweep.state != "running" || std::isnan(sweep.heartbeat_age_s)) return "";
  const bool stale = sweep.heartbeat_age_s > kCoordinatorGoneAfterS;
  const bool dead = !sweep.coordinator_host.empty() && sweep.coordinator_host == this_host &&
                    sweep.coordinator_pid > 0 && !pid_alive(sweep.coordinator_pid);
  if (!stale && !dead) return "";
  return "not running (coordinator last seen " + AgeText(sweep.heartbeat_age_s) + " ago)";
}

std::string GoneStateNow(const SweepRecord& sweep) {
  return CoordinatorGoneState(sweep, ThisHost(), PidAlive);
}

bool RunningNow(const SweepRecord& sweep) {
  return sweep.state == "running" && GoneStateNow(sweep).empty();
}

StatusReport BuildStatusReport(const SweepRecord& sweep, const SweepProgress& p,
                               const SweepActivity& a, const std::vector<SweepWorker>& workers,
                               int64_t checkpoints, const std::string& gone) {
  StatusReport r;
  r.sweep = sweep;
  r.alive = sweep.state == "running" && gone.empty();
  r.shown_state = gone.empty() ? sweep.state : gone;
  r.total = p.pending + p.running + p.done + p.failed;
  r.done = p.done;
  r.failed = p.failed;
  r.pending = p.pending;
  r.episodes_stored = p.episodes_stored;
  r.cpu_seconds = p.cpu_seconds;
  r.checkpoints = checkpoints;
  for (const SweepWorker& w : workers) {
    if (w.held == 0 && !(r.alive && w.serving)) {
      if (w.done > 0) r.workers.push_back({w, 0, 0});
      continue;
    }
    StatusWorker s{w, w.started, 0};
    if (r.alive) s.running = std::max(w.started, std::min(w.held, w.slots));
    s.running = std::min(s.running, w.held);
    s.queued = w.held - s.running;
    r.running += s.running;
    r.workers.push_back(s);
  }
  r.running = std::min(r.running, p.running);
  r.queued = p.running - r.running;  // jobs held by a worker the store does not know too

  r.done_this_run = a.done_this_run;
  double run = sweep.run_seconds;
  if (sweep.state == "running" && !gone.empty() && !std::isnan(sweep.heartbeat_age_s))
    run -= sweep.heartbeat_age_s;  // it ended, unrecorded, at its last heartbeat
  r.run_seconds = std::isnan(run) ? kNan : std::max(0.0, run);
  r.rate = r.run_seconds > 0 ? static_cast<double>(r.done_this_run) / r.run_seconds : kNan;
  const int64_t left = r.pending + p.running;
  r.eta_s = r.alive && r.rate > 0 && left > 0 ? static_cast<double>(left) / r.rate : kNan;
  if (r.alive) {
    r.live_workers = a.live_workers;
    r.set_aside = a.live_set_aside;
  } else {
    r.run_workers = a.run_workers;
    r.run_set_aside = a.set_aside;
  }
  return r;
}

StatusOr<StatusReport> ReadStatusReport(ResultsReader& store, const SweepRecord& sweep) {
  auto p = store.Progress(sweep.name);
  if (!p.ok()) return p.status();
  return ReadStatusReportWith(store, sweep, *p);
}

StatusOr<StatusReport> ReadStatusReportWith(ResultsReader& store, const SweepRecord& sweep,
                                            const SweepProgress& progress) {
  auto a = store.Activity(sweep.name, kWorkerLiveWindowS);
  if (!a.ok()) return a.status();
  auto w = store.SweepWorkers(sweep.name, kWorkerLiveWindowS);
  if (!w.ok()) return w.status();
  auto held = store.CheckpointCount(sweep.name);
  if (!held.ok()) return held.status();
  StatusReport r = BuildStatusReport(sweep, progress, *a, *w, *held,
                                     CoordinatorGoneState(sweep, ThisHost(), PidAlive));
  r.snapshot = store.snapshot();
  return r;
}

std::string StatusText(const StatusReport& r) {
  const SweepRecord& s = r.sweep;
  char buf[512];
  std::string t = "sweep " + s.name + " (" + s.task + "): " + r.shown_state + "\n";
  std::snprintf(buf, sizeof buf,
                "  jobs: %lld total, %lld done, %lld running, %lld queued on workers, %lld "
                "pending, %lld failed\n",
                static_cast<long long>(r.total), static_cast<long long>(r.done),
                static_cast<long long>(r.running), static_cast<long long>(r.queued),
                static_cast<long long>(r.pending), static_cast<long long>(r.failed));
  t += buf;
  if (!std::isnan(r.run_seconds)) {
    std::snprintf(buf, sizeof buf, "  %s: %lld job(s) done in %s",
                  r.alive ? "this run" : "last run", static_cast<long long>(r.done_this_run),
                  FormatClock(r.run_seconds).c_str());
    t += buf;
    if (r.run_seconds > 0) t += " (" + RateText(r.rate) + ")";
    if (r.alive) {
      const int64_t left = r.total - r.done - r.failed;
      t += std::isnan(r.eta_s) ? left == 0 ? "" : "; ETA: unknown (no job done yet in this run)"
                               : "; ETA: " + FormatClock(r.eta_s);
    }
    t += "\n";
  }
  if (r.alive) {
    std::snprintf(buf, sizeof buf, "  live workers: %lld", static_cast<long long>(r.live_workers));
    t += buf;
    if (r.set_aside > 0) t += " (" + std::to_string(r.set_aside) + " set aside: they get no work)";
    t += "\n";
  } else if (r.run_set_aside > 0) {
    t += "  workers of its last run: " + std::to_string(r.run_workers) + " (" +
         std::to_string(r.run_set_aside) + " set aside: they get no work)\n";
  }
  std::snprintf(buf, sizeof buf, "  curve rows stored: %lld",
                static_cast<long long>(r.episodes_stored));
  t += buf;
  if (r.checkpoints > 0)
    t += "; " + std::to_string(r.checkpoints) + " job(s) hold a checkpoint to resume from";
  std::snprintf(buf, sizeof buf, "; CPU time of done jobs: %.1f s\n", r.cpu_seconds);
  t += buf;
  t += "  created " + s.created_at + (s.finished_at.empty() ? "" : ", finished " + s.finished_at) +
       "\n";
  if (!s.note.empty()) t += "  note: " + IndentedLines(s.note, "        ") + "\n";
  if (!s.tags.empty()) {
    t += "  tags:";
    for (const auto& tag : s.tags) t += " " + tag;
    t += "\n";
  }
  if (r.snapshot)
    t += "  (read as an immutable snapshot: the DB's directory is not writable; changes made "
         "meanwhile are not seen)\n";
  return t;
}

std::string StatusJson(const StatusReport& r, int indent) {
  using nlohmann::json;
  const SweepRecord& s = r.sweep;
  json workers = json::array();
  for (const auto& w : r.workers)
    workers.push_back({{"id", w.worker.id},
                       {"host", w.worker.host},
                       {"slots", w.worker.slots},
                       {"serving", r.alive && w.worker.serving},
                       {"set_aside", w.worker.set_aside},
                       {"done", w.worker.done},
                       {"running", w.running},
                       {"queued", w.queued}});
  json o = {
      {"name", s.name},
      {"task", s.task},
      {"state", s.state},
      {"running_now", r.alive},
      {"shown_state", r.shown_state},
      {"jobs",
       {{"total", r.total},
        {"done", r.done},
        {"running", r.running},
        {"queued", r.queued},
        {"pending", r.pending},
        {"failed", r.failed}}},
      {"run",
       {{"claimed_at", s.claimed_at.empty() ? json() : json(s.claimed_at)},
        {"seconds", JsonNumber(r.run_seconds)},
        {"done", r.done_this_run},
        {"rate_jobs_per_s", JsonNumber(r.rate)}}},
      {"eta_s", JsonNumber(r.eta_s)},
      {"live_workers", r.live_workers},
      {"set_aside_workers", r.alive ? r.set_aside : r.run_set_aside},
      {"workers", workers},
      {"curve_rows", r.episodes_stored},
      {"checkpoints", r.checkpoints},
      {"cpu_seconds", r.cpu_seconds},
      {"coordinator",
       {{"host", s.coordinator_host},
        {"pid", s.coordinator_pid},
        {"heartbeat_age_s", JsonNumber(s.heartbeat_age_s)}}},
      {"created_at", s.created_at},
      {"finished_at", s.finished_at.empty() ? json() : json(s.finished_at)},
      {"note", s.note},
      {"tags", s.tags},
      {"snapshot", r.snapshot},
  };
  return o.dump(indent);
}

}  // namespace dpw
