#include "coordinator/analysis/report.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

#include "coordinator/analysis/text_format.h"

namespace dpw {
namespace {

std::vector<std::string> CellKeys(const std::vector<CellResult>& cells) {
  std::set<std::string> keys;
  for (const auto& c : cells)
    for (const auto& [k, v] : c.cell) keys.insert(k);
  return {keys.begin(), keys.end()};
}

}  // namespace

Status WriteResults(ResultsStore& store, const std::string& sweep, ReportFormat format,
                    int64_t window, std::FILE* out) {
  auto cells = store.CellResults(sweep, window);
  if (!cells.ok()) return cells.status();
  const auto keys = CellKeys(*cells);
  bool any_test = false;
  for (const auto& c : *cells) any_test |= !std::isnan(c.mean_test);
  std::string text;
  if (format == ReportFormat::kJson) {
    nlohmann::json arr = nlohmann::json::array();
    for (const auto& c : *cells) {
      const nlohmann::json cell = CellJson(c.cell);
      nlohmann::json row = {{"cell", cell}, {"seeds_done", c.seeds_done}, {"final_mean", c.mean},
                            {"final_stddev", c.stddev}, {"final_ci95", c.ci95}};
      if (any_test) {
        row["test_mean"] = std::isnan(c.mean_test) ? nlohmann::json() : nlohmann::json(c.mean_test);
        row["test_ci95"] = std::isnan(c.ci95_test) ? nlohmann::json() : nlohmann::json(c.ci95_test);
      }
      arr.push_back(row);
    }
    text = nlohmann::json({{"sweep", sweep}, {"window", window}, {"cells", arr}}).dump(1) + "\n";
  } else if (format == ReportFormat::kCsv) {
    for (const auto& k : keys) text += k + ",";
    text += "seeds_done,final_mean,final_stddev,final_ci95";
    text += any_test ? ",test_mean,test_ci95\n" : "\n";
    for (const auto& c : *cells) {
      for (const auto& k : keys) {
        auto it = c.cell.find(k);
        text += (it == c.cell.end() ? "" : CsvField(ParamValueToString(it->second))) + ",";
      }
      text += std::to_string(c.seeds_done) + "," + RoundTripNumber(c.mean) + "," + RoundTripNumber(c.stddev) + "," + RoundTripNumber(c.ci95);
      if (any_test) text += "," + RoundTripNumber(c.mean_test) + "," + RoundTripNumber(c.ci95_test);
      text += "\n";
    }
  } else {
    char buf[256];
    std::string head;
    for (const auto& k : keys) {
      std::snprintf(buf, sizeof buf, "%-12s ", k.c_str());
      head += buf;
    }
    std::snprintf(buf, sizeof buf, "%6s  %-24s", "seeds", ("final return (last " + std::to_string(window) + ")").c_str());
    head += buf;
    if (any_test) head += "  test return";
    text = head + "\n";
    for (const auto& c : *cells) {
      for (const auto& k : keys) {
        std::snprintf(buf, sizeof buf, "%-12s ", CellValueText(c.cell, k).c_str());
        text += buf;
      }
      std::snprintf(buf, sizeof buf, "%6lld  %10.2f ± %-10.2f", static_cast<long long>(c.seeds_done),
                    c.mean, c.ci95);
      text += buf;
      if (any_test && !std::isnan(c.mean_test)) {
        std::snprintf(buf, sizeof buf, "  %10.2f ± %.2f", c.mean_test, c.ci95_test);
        text += buf;
      }
      text += "\n";
    }
    if (cells->empty()) text += "(no finished jobs yet)\n";
  }
  return WriteAll(out, text);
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

bool PidIsAlive(int64_t pid) { return !(kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH); }

std::string LocalHostName() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) return "";
  return host;
}

Status WriteStatus(ResultsStore& store, const SweepRecord& sweep, std::FILE* out) {
  auto p = store.Progress(sweep.name);
  if (!p.ok()) return p.status();
  // Workers are recorded every few seconds while a coordinator runs: 15 s means live.
  auto a = store.Activity(sweep.name, 15.0, 60.0);
  if (!a.ok()) return a.status();
  auto held = store.CheckpointCount(sweep.name);
  if (!held.ok()) return held.status();
  const std::string checkpoints =
      *held > 0 ? "; " + std::to_string(*held) + " job(s) hold a checkpoint to resume from" : "";
  const int64_t total = p->pending + p->running + p->done + p->failed;
  const int64_t left = p->pending + p->running;
  const double rate = static_cast<double>(a->done_recently) / a->rate_window_s;
  const std::string gone = CoordinatorGoneState(sweep, LocalHostName(), PidIsAlive);
  std::string activity;
  char buf[1024];
  const std::string aside =
      a->set_aside > 0 ? " (" + std::to_string(a->set_aside) + " set aside: they get no work)" : "";
  if (gone.empty()) {
    const std::string eta = left == 0 ? "done"
                            : rate > 0
                                ? FormatClock(static_cast<double>(left) / rate)
                                : "unknown (no job finished in the last minute)";
    std::snprintf(buf, sizeof buf, "; throughput: %.1f jobs/s over the last minute; ETA: %s", rate,
                  eta.c_str());
    activity = buf;
  }
  std::snprintf(buf, sizeof buf,
                "sweep %s (%s): %s\n  jobs: %lld total, %lld done, %lld running, %lld pending, "
                "%lld failed\n  live workers: %lld%s%s\n  curve rows stored: %lld%s; CPU time of "
                "done jobs: %.1f s\n  created %s%s%s\n%s",
                sweep.name.c_str(), sweep.task.c_str(),
                gone.empty() ? sweep.state.c_str() : gone.c_str(), static_cast<long long>(total),
                static_cast<long long>(p->done), static_cast<long long>(p->running),
                static_cast<long long>(p->pending), static_cast<long long>(p->failed),
                static_cast<long long>(a->live_workers), aside.c_str(), activity.c_str(),
                static_cast<long long>(p->episodes_stored), checkpoints.c_str(), p->cpu_seconds,
                sweep.created_at.c_str(), sweep.finished_at.empty() ? "" : ", finished ",
                sweep.finished_at.c_str(),
                store.snapshot() ? "  (read as an immutable snapshot: the DB's directory is not "
                                   "writable; changes made meanwhile are not seen)\n"
                                 : "");
  return WriteAll(out, buf);
}

Status WriteExport(ResultsStore& store, const std::string& sweep, ReportFormat format,
                   std::FILE* out) {
  bool first = true;
  std::vector<std::string> keys;
  if (format == ReportFormat::kJson) {
    if (Status s = WriteAll(out, "["); !s.ok()) return s;
  }
  Status st = store.ExportCurves(sweep, [&](const ExportRow& r) -> Status {
    const EpisodeStats& e = r.stats;
    if (format == ReportFormat::kJson) {
      nlohmann::json o = {{"job_id", r.job_id}, {"seed", r.seed}};
      for (const auto& [k, v] : r.cell) o[k] = ParamJson(v);
      o["episode"] = e.episode;
      o["train_return"] = e.train_return;
      o["test_return"] = e.has_test() ? nlohmann::json(e.test_return) : nlohmann::json();
      o["steps"] = e.steps;
      o["n_states"] = e.n_states;
      o["n_actions"] = e.n_actions;
      const std::string s = (first ? "\n" : ",\n") + o.dump();
      first = false;
      return WriteAll(out, s);
    }
    std::string line;
    if (first) {
      for (const auto& [k, v] : r.cell) keys.push_back(k);
      line = "job_id,seed,";
      for (const auto& k : keys) line += k + ",";
      line += "episode,train_return,test_return,steps,n_states,n_actions\n";
      first = false;
    }
    line += r.job_id + "," + std::to_string(r.seed) + ",";
    for (const auto& k : keys) {
      auto it = r.cell.find(k);
      line += (it == r.cell.end() ? "" : CsvField(ParamValueToString(it->second))) + ",";
    }
    line += std::to_string(e.episode) + "," + RoundTripNumber(e.train_return) + "," +
            (e.has_test() ? RoundTripNumber(e.test_return) : "") + "," + std::to_string(e.steps) + "," +
            std::to_string(e.n_states) + "," + std::to_string(e.n_actions) + "\n";
    return WriteAll(out, line);
  });
  if (!st.ok()) return st;
  if (format == ReportFormat::kJson) return WriteAll(out, first ? "]\n" : "\n]\n");
  if (first) return WriteAll(out, "job_id,seed,episode,train_return,test_return,steps,n_states,n_actions\n");
  return Status::Ok();
}

}  // namespace dpw
