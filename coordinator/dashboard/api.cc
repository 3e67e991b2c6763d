#include "coordinator/dashboard/api.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "coordinator/analysis/compare.h"
#include "coordinator/analysis/report.h"
#include "coordinator/analysis/status_report.h"
#include "coordinator/analysis/text_format.h"
#include "coordinator/spec/spec_description.h"
#include "coordinator/store/results_reader.h"

namespace dpw::dashboard {

using nlohmann::json;

Reply ErrorReply(int status, const std::string& message) {
  Reply r;
  r.status = status;
  r.body = json({{"error", message}}).dump() + "\n";
  return r;
}

namespace {

Reply JsonReply(const json& j) {
  Reply r;
  r.body = j.dump() + "\n";
  return r;
}

// The HTTP status of a store error.
int StatusOf(const Status& s) {
  switch (s.code()) {
    case Status::Code::kNotFound:
      return 404;
    case Status::Code::kInvalidArgument:
      return 400;
    default:
      return 500;
  }
}

Reply FromStatus(const Status& s) { return ErrorReply(StatusOf(s), s.message()); }

// Splits "/api/a/b" into {"a", "b"}.
std::vector<std::string> Segments(const std::string& path) {
  std::vector<std::string> out;
  size_t i = 5;  // after "/api/"
  while (i <= path.size()) {
    size_t j = path.find('/', i);
    if (j == std::string::npos) j = path.size();
    if (j > i) out.push_back(path.substr(i, j - i));
    i = j + 1;
  }
  return out;
}

// Returns "" when every parameter of `q` is in `allowed`, else the 400 message.
std::string UnknownParameter(const Query& q, const std::set<std::string>& allowed) {
  for (const auto& [k, v] : q) {
    if (allowed.count(k)) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    return "unknown query parameter '" + k + "'" +
           (list.empty() ? " (this route takes none)" : " (this route takes: " + list + ")");
  }
  return "";
}

// The single value of parameter `name` ("" when absent).
std::string Param(const Query& q, const std::string& name) {
  auto it = q.find(name);
  return it == q.end() ? "" : it->second;
}

// Parses parameter `name` as an integer in [lo, hi]; `*out` keeps its value when absent.
std::string IntParam(const Query& q, const std::string& name, int64_t lo, int64_t hi,
                     int64_t* out) {
  const std::string v = Param(q, name);
  if (v.empty()) return "";
  char* end = nullptr;
  errno = 0;
  const long long n = std::strtoll(v.c_str(), &end, 10);
  if (errno != 0 || *end != '\0' || n < lo || n > hi)
    return "query parameter '" + name + "': '" + v + "' is not an integer in [" +
           std::to_string(lo) + ", " + std::to_string(hi) + "]";
  *out = n;
  return "";
}

// Parses parameter `metric` ("train" by default).
std::string MetricParam(const Query& q, Metric* out) {
  const std::string v = Param(q, "metric");
  if (v.empty() || v == "train") {
    *out = Metric::kTrain;
  } else if (v == "test") {
    *out = Metric::kTest;
  } else {
    return "query parameter 'metric': '" + v + "' is neither train nor test";
  }
  return "";
}

// Runs `write` into a memory buffer and returns what it wrote.
template <typename F>
StatusOr<std::string> Capture(F&& write) {
  char* buf = nullptr;
  size_t len = 0;
  std::FILE* f = open_memstream(&buf, &len);
  if (!f) return Status::IoError("open_memstream failed");
  Status s = write(f);
  std::fclose(f);
  std::string text(buf ? buf : "", len);
  std::free(buf);
  if (!s.ok()) return s;
  return text;
}

json SweepSummary(ResultsReader& store, const SweepRecord& rec) {
  json j = {{"name", rec.name},          {"task", rec.task},
            {"state", rec.state},        {"n_jobs", rec.n_jobs},
            {"created_at", rec.created_at}, {"finished_at", rec.finished_at},
            {"description", SpecDescription(rec.spec)}};
  const std::string gone = GoneStateNow(rec);
  j["running"] = RunningNow(rec);
  if (!gone.empty()) j["state_text"] = gone;
  auto p = store.Progress(rec.name);
  if (p.ok()) {
    j["pending"] = p->pending;
    j["in_flight"] = p->running;
    j["done"] = p->done;
    j["failed"] = p->failed;
    j["episodes_stored"] = p->episodes_stored;
    j["cpu_seconds"] = p->cpu_seconds;
  }
  return j;
}

}  // namespace

// The routes, with access to the Api's cache.
class ApiRoutes {
 public:
  static json JobJson(const JobListing& j) {
    json o = {{"job_id", j.id},
              {"seed", j.seed},
              {"state", JobStateName(j.state)},
              {"attempts", j.attempts},
              {"failures", j.failures},
              {"worker", j.worker},
              {"error", j.error},
              {"cpu_seconds", j.cpu_seconds}};
    if (!j.cell.empty()) o["cell"] = CellJson(j.cell);
    return o;
  }

  static Reply Jobs(ResultsReader& store, const SweepRecord& rec, const Query& q) {
    if (auto e = UnknownParameter(q, {"state", "limit"}); !e.empty()) return ErrorReply(400, e);
    std::optional<JobState> state;
    const std::string st = Param(q, "state");
    if (!st.empty()) {
      bool known = false;
      for (JobState k :
           {JobState::kPending, JobState::kRunning, JobState::kDone, JobState::kFailed})
        if (st == JobStateName(k)) {
          state = k;
          known = true;
        }
      if (!known)
        return ErrorReply(
            400, "query parameter 'state': '" + st + "' is none of pending, running, done, failed");
    }
    int64_t limit = 1000;
    if (auto e = IntParam(q, "limit", 1, 1000000, &limit); !e.empty()) return ErrorReply(400, e);
    auto jobs = store.ListJobs(rec.name, state, limit);
    if (!jobs.ok()) return FromStatus(jobs.status());
    json arr = json::array();
    for (const auto& j : *jobs) arr.push_back(JobJson(j));
    return JsonReply({{"sweep", rec.name}, {"jobs", arr}});
  }

  static Reply Workers(ResultsReader& store, const SweepRecord& rec, const Query& q) {
    if (auto e = UnknownParameter(q, {}); !e.empty()) return ErrorReply(400, e);
    auto ws = store.SweepWorkers(rec.name, kWorkerLiveWindowS);
    if (!ws.ok()) return FromStatus(ws.status());
    const bool alive = RunningNow(rec);
    json arr = json::array();
    for (const auto& w : *ws)
      arr.push_back({{"id", w.id},
                     {"host", w.host},
                     {"slots", w.slots},
                     {"serving", alive && w.serving},
                     {"set_aside", w.set_aside},
                     {"done", w.done},
                     {"held", w.held},
                     {"started", w.started},
                     {"last_seen_age_s", JsonNumber(w.last_seen_age_s)}});
    return JsonReply({{"sweep", rec.name}, {"workers", arr}});
  }

  static Reply Job(ResultsReader& store, const std::string& id, const Query& q) {
    if (auto e = UnknownParameter(q, {}); !e.empty()) return ErrorReply(400, e);
    auto d = store.GetJob(id);
    if (!d.ok()) return FromStatus(d.status());
    if (!*d) return ErrorReply(404, "no job '" + id + "'");
    auto curve = store.JobCurve(id);
    if (!curve.ok()) return FromStatus(curve.status());
    json j = JobJson((*d)->summary);
    j["task"] = (*d)->task;
    j["episodes"] = (*d)->episodes;
    j["params"] = CellJson((*d)->params);
    j["assigned_at"] = (*d)->assigned_at;
    j["finished_at"] = (*d)->finished_at;
    j["digest"] = (*d)->digest;
    j["sweeps"] = (*d)->sweeps;
    // Every attempt: the failed ones from the history, then the current or last one.
    auto failures = store.AttemptFailures(id);
    if (!failures.ok()) return FromStatus(failures.status());
    json attempts = json::array();
    for (const auto& f : *failures)
      attempts.push_back({{"attempt", f.attempt}, {"worker", f.worker}, {"outcome", "failed"},
                          {"error", f.error}, {"at", f.at}});
    const JobListing& sum = (*d)->summary;
    if (sum.attempts > 0 && (failures->empty() || failures->back().attempt < sum.attempts))
      attempts.push_back({{"attempt", sum.attempts},
                          {"worker", sum.worker},
                          {"outcome", JobStateName(sum.state)},
                          {"error", sum.state == JobState::kFailed ? sum.error : ""},
                          {"at", (*d)->finished_at.empty() ? (*d)->assigned_at : (*d)->finished_at}});
    j["attempt_history"] = attempts;
    json episode = json::array(), train = json::array(), test = json::array(),
         n_states = json::array(), n_actions = json::array();
    for (const auto& e : *curve) {
      episode.push_back(e.episode);
      train.push_back(JsonNumber(e.train_return));
      test.push_back(JsonNumber(e.test_return));
      n_states.push_back(e.n_states);
      n_actions.push_back(e.n_actions);
    }
    j["curve"] = {{"episode", episode},
                  {"train_return", train},
                  {"test_return", test},
                  {"n_states", n_states},
                  {"n_actions", n_actions}};
    return JsonReply(j);
  }

  // Sets `*clock` when a sweep is marked running (its `running` flag then depends on
  // whether its coordinator's process lives).
  static Reply Sweeps(Api& api, ResultsReader& store, const Query& q, bool* clock) {
    if (auto e = UnknownParameter(q, {}); !e.empty()) return ErrorReply(400, e);
    auto all = store.ListSweeps();
    if (!all.ok()) return FromStatus(all.status());
    json arr = json::array();
    for (const auto& rec : *all) {
      if (rec.state == "running") *clock = true;
      arr.push_back(SweepSummary(store, rec));
    }
    return JsonReply({{"db", api.db_path()}, {"sweeps", arr}});
  }

  static Reply Sweep(Api& api, ResultsReader& store, const SweepRecord& rec, const Query& q) {
    if (auto e = UnknownParameter(q, {}); !e.empty()) return ErrorReply(400, e);
    // `status --format json`, with the description (while the sweep runs, its stored
    // curve rows and CPU time up to kStoredRowsAge old).
    auto p = api.SummaryProgress(store, rec);
    if (!p.ok()) return FromStatus(p.status());
    auto r = ReadStatusReportWith(store, rec, *p);
    if (!r.ok()) return FromStatus(r.status());
    json j = json::parse(StatusJson(*r, -1));
    j["description"] = SpecDescription(rec.spec);
    return JsonReply(j);
  }

  static Reply Cells(Api& api, ResultsReader& store, const SweepRecord& rec, const Query& q) {
    if (auto e = UnknownParameter(q, {"last"}); !e.empty()) return ErrorReply(400, e);
    int64_t last = 20;
    if (auto e = IntParam(q, "last", 1, 1000000000, &last); !e.empty()) return ErrorReply(400, e);
    ReportOptions opt;
    opt.sweeps = {rec.name};
    opt.window = last;
    opt.keys = api.Keys(store, rec.name);
    auto text = Capture([&](std::FILE* f) { return WriteResults(store, opt, ReportFormat::kJson, f); });
    if (!text.ok()) return FromStatus(text.status());
    Reply r;
    r.body = std::move(text).value();
    return r;
  }

  static Reply Compare(Api& api, ResultsReader& store, const SweepRecord& rec, const Query& q) {
    if (auto e = UnknownParameter(q, {"by", "metric", "last", "at_episode"}); !e.empty())
      return ErrorReply(400, e);
    ValueRule rule;
    if (auto e = MetricParam(q, &rule.metric); !e.empty()) return ErrorReply(400, e);
    rule.last = rule.metric == Metric::kTest ? 1 : 20;
    if (auto e = IntParam(q, "last", 1, 1000000000, &rule.last); !e.empty())
      return ErrorReply(400, e);
    if (auto e = IntParam(q, "at_episode", 0, 1000000000, &rule.at_episode); !e.empty())
      return ErrorReply(400, e);
    CompareOptions opt;
    opt.sweeps = {rec.name};
    if (!Param(q, "by").empty()) opt.by = Param(q, "by");
    opt.keys = api.Keys(store, rec.name);
    auto text =
        Capture([&](std::FILE* f) { return WriteComparison(store, opt, rule, ReportFormat::kJson, f); });
    if (!text.ok()) {
      // Nothing to compare (one value per cell, no done job) is an answer, not an error.
      if (text.status().code() == Status::Code::kInvalidArgument ||
          text.status().code() == Status::Code::kNotFound)
        return JsonReply(
            {{"sweep", rec.name}, {"pairs", json::array()}, {"note", text.status().message()}});
      return FromStatus(text.status());
    }
    Reply r;
    r.body = std::move(text).value();
    return r;
  }

  static Reply Curves(ResultsReader& store, const SweepRecord& rec, const Query& q) {
    if (auto e = UnknownParameter(q, {"metric"}); !e.empty()) return ErrorReply(400, e);
    Metric metric = Metric::kTrain;
    if (auto e = MetricParam(q, &metric); !e.empty()) return ErrorReply(400, e);
    auto curves = store.MeanCurves(rec.name, metric);
    if (!curves.ok()) return FromStatus(curves.status());
    json cells = json::array();
    for (const auto& c : *curves) {
      json episode = json::array(), mean = json::array(), ci95 = json::array(), n = json::array();
      for (const auto& pt : c.points) {
        episode.push_back(pt.episode);
        mean.push_back(JsonNumber(pt.mean));
        ci95.push_back(JsonNumber(pt.ci95));
        n.push_back(pt.n);
      }
      cells.push_back({{"cell", CellJson(c.cell)},
                       {"episode", episode},
                       {"mean", mean},
                       {"ci95", ci95},
                       {"n", n}});
    }
    Reply r;
    r.body = json({{"sweep", rec.name},
                   {"metric", metric == Metric::kTest ? "test" : "train"},
                   {"cells", cells}})
                 .dump() +
             "\n";
    return r;
  }
};

Api::Api(std::string db_path, KeysOf keys_of, std::function<ReplyCache::Clock::time_point()> now)
    : db_path_(std::move(db_path)),
      keys_of_(std::move(keys_of)),
      now_(now),
      cache_(Probe{[this] { return DataVersion(); },
                   [this](const std::string& sweep) { return Counts(sweep); }},
             std::move(now)) {}

StatusOr<SweepProgress> Api::SummaryProgress(ResultsReader& store, const SweepRecord& rec) {
  const auto now = now_();
  std::optional<SweepProgress> last;
  if (rec.state == "running") {
    std::lock_guard<std::mutex> lock(progress_mu_);
    auto it = full_progress_.find(rec.name);
    if (it != full_progress_.end() && now - it->second.at < kStoredRowsAge)
      last = it->second.progress;
  }
  if (!last) {
    auto full = store.Progress(rec.name);
    if (!full.ok()) return full.status();
    std::lock_guard<std::mutex> lock(progress_mu_);
    if (rec.state == "running")
      full_progress_[rec.name] = {*full, now};
    else
      full_progress_.erase(rec.name);
    return *full;
  }
  auto all = store.ProgressOfAll();
  if (!all.ok()) return all.status();
  auto it = all->find(rec.name);
  SweepProgress p = it == all->end() ? SweepProgress{} : it->second;
  p.episodes_stored = last->episodes_stored;
  p.cpu_seconds = last->cpu_seconds;
  return p;
}

std::optional<int64_t> Api::DataVersion() {
  std::lock_guard<std::mutex> lock(probe_mu_);
  if (!probe_store_) {
    auto opened = ResultsReader::Open(db_path_);
    if (!opened.ok()) return std::nullopt;
    probe_store_ = std::move(opened).value();
  }
  auto v = probe_store_->DataVersion();
  if (!v.ok()) {
    probe_store_.reset();  // opened again next time
    return std::nullopt;
  }
  return *v;
}

std::optional<DoneCounts> Api::Counts(const std::string& sweep) {
  std::lock_guard<std::mutex> lock(probe_mu_);
  const auto now = std::chrono::steady_clock::now();
  if (counts_.empty() || now - counts_at_ >= std::chrono::seconds(1)) {
    counts_.clear();
    auto opened = ResultsReader::Open(db_path_);
    if (!opened.ok()) return std::nullopt;
    auto all = (*opened)->ProgressOfAll();
    if (!all.ok()) return std::nullopt;
    for (const auto& [name, p] : *all) counts_[name] = {p.done, p.failed};
    counts_at_ = now;
  }
  auto it = counts_.find(sweep);
  if (it == counts_.end()) return std::nullopt;
  return it->second;
}

namespace {

// The cache key of a request: its path and every query parameter, unambiguously.
std::string CacheKey(const std::string& path, const Query& query) {
  std::string key = path;
  for (const auto& [k, v] : query) {
    key += '\0';
    key += k;
    key += '\0';
    key += v;
  }
  return key;
}

}  // namespace

Reply Api::Handle(const std::string& path, const Query& query) {
  // By value: a table's refresh may run on the cache's thread after this returns.
  return cache_.Get(CacheKey(path, query), [this, path, query] { return Compute(path, query); });
}

Computed Api::Compute(const std::string& path, const Query& query) {
  Computed c;
  const std::vector<std::string> seg = Segments(path);
  if (seg.empty()) {
    c.reply = ErrorReply(404, "no such route: " + path);
    return c;
  }
  auto opened = ResultsReader::Open(db_path_);
  if (!opened.ok()) {
    c.reply = FromStatus(opened.status());
    return c;
  }
  ResultsReader& store = **opened;
  if (seg[0] == "sweeps" && seg.size() == 1) {
    c.reply = ApiRoutes::Sweeps(*this, store, query, &c.fresh.clock);
    return c;
  }
  if (seg[0] == "sweeps" && seg.size() <= 3) {
    auto rec = store.GetSweep(seg[1]);
    if (!rec.ok()) {
      c.reply = FromStatus(rec.status());
      return c;
    }
    if (!*rec) {
      c.reply = ErrorReply(404, "no sweep named '" + seg[1] + "'");
      return c;
    }
    const SweepRecord& r = **rec;
    if (seg.size() == 2) {
      c.fresh.clock = true;  // ages, rates and the ETA
      c.reply = ApiRoutes::Sweep(*this, store, r, query);
      return c;
    }
    const std::string& what = seg[2];
    if (what == "cells" || what == "curves" || what == "compare") {
      c.fresh.table = true;
      c.fresh.sweep = r.name;
      c.reply = what == "cells"    ? ApiRoutes::Cells(*this, store, r, query)
                : what == "curves" ? ApiRoutes::Curves(store, r, query)
                                   : ApiRoutes::Compare(*this, store, r, query);
      return c;
    }
    if (what == "jobs") {
      c.reply = ApiRoutes::Jobs(store, r, query);
      return c;
    }
    if (what == "workers") {
      c.fresh.table = true;  // what the page asks for with the tables
      c.fresh.clock = true;  // last reports' ages, whether the coordinator lives
      c.reply = ApiRoutes::Workers(store, r, query);
      return c;
    }
  }
  if (seg[0] == "jobs" && seg.size() == 2) {
    c.reply = ApiRoutes::Job(store, seg[1], query);
    return c;
  }
  c.reply = ErrorReply(404, "no such route: " + path);
  return c;
}

}  // namespace dpw::dashboard
