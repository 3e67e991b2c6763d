// ResultsReader: what reports read (sweeps, jobs, checkpoints, results, curves).
#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <unordered_map>
#include <utility>

#include "common/job_id.h"
#include "coordinator/store/results_reader.h"
#include "coordinator/store/schema.h"
#include "coordinator/store/sqlite_handle.h"
#include "coordinator/store/store_impl.h"

namespace dpw {

using store::BindEpisode;
using store::BindParam;
using store::CanonicalJson;
using store::CurveInsertSql;
using store::Db;
using store::IsFinalSweepState;
using store::kBusyTimeoutMs;
using store::kCurveBatchRows;
using store::kMaxTransactionAge;
using store::kMaxTransactionStatements;
using store::ParseJobState;
using store::ParseParamJson;
using store::ResetOnExit;
using store::Stmt;

namespace {

// The columns ReadSweep reads, for a file of schema `version`.
std::string SweepColumns(int version) {
  return std::string("name, task, spec, n_jobs, state, created_at, COALESCE(finished_at, ''), ") +
         (version >= 2 ? "COALESCE(coordinator_host, ''), COALESCE(coordinator_pid, 0), "
                         "(julianday('now') - julianday(heartbeat_at)) * 86400.0"
                       : "'', 0, NULL") +
         (version >= 4
              ? ", COALESCE(note, ''), COALESCE(claimed_at, ''), "
                "(julianday(COALESCE(finished_at, 'now')) - julianday(claimed_at)) * 86400.0"
              : ", '', '', NULL");
}

SweepRecord ReadSweep(const Stmt& s) {
  SweepRecord r;
  r.name = s.Text(0);
  r.task = s.Text(1);
  r.spec = s.Text(2);
  r.n_jobs = s.Int(3);
  r.state = s.Text(4);
  r.created_at = s.Text(5);
  r.finished_at = s.Text(6);
  r.coordinator_host = s.Text(7);
  r.coordinator_pid = s.Int(8);
  r.heartbeat_age_s = s.DoubleOrNan(9);
  r.note = s.Text(10);
  r.claimed_at = s.Text(11);
  r.run_seconds = s.DoubleOrNan(12);
  return r;
}

}  // namespace

StatusOr<std::optional<SweepRecord>> ResultsReader::GetSweep(const std::string& name) {
  STORE_ASSIGN_OR_RETURN(s, impl_->db.Prepare("SELECT " + SweepColumns(impl_->version) +
                                              " FROM sweeps WHERE name = ?1"));
  STORE_RETURN_IF_ERROR(s.BindText(1, name));
  STORE_ASSIGN_OR_RETURN(row, s.Step());
  if (!row) return std::optional<SweepRecord>();
  SweepRecord r = ReadSweep(s);
  STORE_ASSIGN_OR_RETURN(tags, impl_->TagsOf(name));
  r.tags = std::move(tags[name]);
  return std::optional<SweepRecord>(std::move(r));
}

StatusOr<std::vector<SweepRecord>> ResultsReader::ListSweeps() {
  STORE_ASSIGN_OR_RETURN(s, impl_->db.Prepare("SELECT " + SweepColumns(impl_->version) +
                                              " FROM sweeps ORDER BY created_at, rowid"));
  std::vector<SweepRecord> out;
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, s.Step());
    if (!row) break;
    out.push_back(ReadSweep(s));
  }
  STORE_ASSIGN_OR_RETURN(tags, impl_->TagsOf(""));
  for (auto& r : out) r.tags = std::move(tags[r.name]);
  return out;
}

StatusOr<std::vector<StoredJob>> ResultsReader::LoadSweepJobs(
    const std::string& sweep,
    const std::function<const TaskSchema*(const std::string&)>& schema_of) {
  return LoadMembers(sweep, &schema_of);
}

StatusOr<std::vector<StoredJob>> ResultsReader::LoadSweepJobStates(const std::string& sweep) {
  return LoadMembers(sweep, nullptr);
}

StatusOr<std::vector<StoredJob>> ResultsReader::LoadMembers(
    const std::string& sweep,
    const std::function<const TaskSchema*(const std::string&)>* schema_of) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
  STORE_ASSIGN_OR_RETURN(
      s, m.db.Prepare(std::string("SELECT j.id, j.state, j.attempts, j.failures, "
                                  "COALESCE(j.error, ''), j.task, j.seed, j.episodes, j.params, ") +
                      (m.version >= 3 ? "c.next_episode, c.digest_state" : "NULL, NULL") +
                      " FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id " +
                      (m.version >= 3 ? "LEFT JOIN checkpoints AS c ON c.job = j.key " : "") +
                      "WHERE sj.sweep = ?1 ORDER BY sj.position"));
  STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
  std::vector<StoredJob> out;
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, s.Step());
    if (!row) break;
    StoredJob sj;
    sj.id = s.Text(0);
    const std::string what = m.path + ": job " + sj.id;
    if (!ParseJobState(s.Text(1), &sj.state))
      return Status::Corruption(what + ": unknown state '" + s.Text(1) + "'");
    sj.attempts = s.Int(2);
    sj.failures = s.Int(3);
    sj.error = s.Text(4);
    if (!s.IsNull(9)) {
      sj.resume_at = s.Int(9);
      sj.resume_digest = std::strtoull(s.Text(10).c_str(), nullptr, 16);
    }
    if (schema_of) {  // rebuild the job, and check it is still the job of this id
      const std::string task = s.Text(5);
      const TaskSchema* schema = *schema_of ? (*schema_of)(task) : nullptr;
      if (!schema) return Status::InvalidArgument(what + ": unknown task '" + task + "'");
      STORE_ASSIGN_OR_RETURN(given, ParseParamJson(s.Text(8), what + ": params"));
      auto job = MakeJob(*schema, given, s.Int(6), s.Int(7));
      if (!job.ok()) return Status::Corruption(what + ": stored job: " + job.status().message());
      sj.job = std::move(job).value();
      if (JobId(sj.job) != sj.id)
        return Status::Corruption(what + ": its stored parameters give another id (" +
                                  JobId(sj.job) + "); did task '" + task + "' change?");
    }
    out.push_back(std::move(sj));
  }
  return out;
}

// --- checkpoints ---

StatusOr<std::optional<StoredCheckpoint>> ResultsReader::LoadCheckpoint(const std::string& id) {
  Impl& m = *impl_;
  if (m.version < 3) return std::optional<StoredCheckpoint>();
  STORE_ASSIGN_OR_RETURN(
      s, m.db.Prepare("SELECT c.next_episode, c.digest_state, c.record FROM checkpoints AS c "
                      "JOIN jobs AS j ON j.key = c.job WHERE j.id = ?1"));
  STORE_RETURN_IF_ERROR(s.BindText(1, id));
  STORE_ASSIGN_OR_RETURN(row, s.Step());
  if (!row) return std::optional<StoredCheckpoint>();
  StoredCheckpoint c;
  c.next_episode = s.Int(0);
  c.digest_state = std::strtoull(s.Text(1).c_str(), nullptr, 16);
  c.record = s.Blob(2);
  return std::optional<StoredCheckpoint>(std::move(c));
}

StatusOr<int64_t> ResultsReader::CheckpointCount(const std::string& sweep) {
  Impl& m = *impl_;
  if (m.version < 3) return int64_t{0};
  // From the few checkpoints to their jobs and memberships (CROSS JOIN keeps that order:
  // never a scan of the sweep's members).
  STORE_ASSIGN_OR_RETURN(
      s, m.db.Prepare("SELECT COUNT(*) FROM checkpoints AS c CROSS JOIN jobs AS j CROSS JOIN "
                      "sweep_jobs AS sj WHERE j.key = c.job AND sj.sweep = ?1 AND "
                      "sj.job_id = j.id"));
  STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
  STORE_ASSIGN_OR_RETURN(row, s.Step());
  return row ? s.Int(0) : int64_t{0};
}

// --- queries ---

StatusOr<int64_t> ResultsReader::DataVersion() { return impl_->db.QueryInt("PRAGMA data_version"); }

StatusOr<SweepProgress> ResultsReader::Progress(const std::string& sweep) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
  if (m.version >= 7) {  // the writer's counts: one row
    STORE_ASSIGN_OR_RETURN(
        s, m.db.Prepare("SELECT c.pending, c.running, c.done, c.failed, c.episodes, "
                        "c.cpu_seconds, w.n_jobs FROM sweeps AS w JOIN sweep_counts AS c ON "
                        "c.sweep = w.name WHERE w.name = ?1"));
    STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
    STORE_ASSIGN_OR_RETURN(row, s.Step());
    SweepProgress p;
    if (row) {
      p.pending = s.Int(0);
      p.running = s.Int(1);
      p.done = s.Int(2);
      p.failed = s.Int(3);
      p.episodes_stored = s.Int(4);
      p.cpu_seconds = s.Double(5);
    }
    if (auto d = m.count_deltas.find(sweep); d != m.count_deltas.end()) {
      p.episodes_stored += d->second.episodes;
      p.cpu_seconds += d->second.cpu_seconds;
    }
    m.AddUnwrittenCounts(sweep, row ? s.Int(6) : 0, &p);
    return p;
  }
  STORE_ASSIGN_OR_RETURN(
      s, m.db.Prepare(
             "SELECT COALESCE(SUM(j.state = 'pending'), 0), COALESCE(SUM(j.state = 'running'), 0), "
             "COALESCE(SUM(j.state = 'done'), 0), COALESCE(SUM(j.state = 'failed'), 0), "
             // A done job's rows are its episodes 0..n−1: the last one's key, found in the
             // primary key, counts them without reading them all.
             "COALESCE(SUM(CASE WHEN j.state = 'done' THEN (SELECT MAX(c.episode) + 1 FROM "
             "curve_rows AS c WHERE c.job = j.key) ELSE (SELECT count(*) FROM curve_rows AS c "
             "WHERE c.job = j.key) END), 0), "
             "COALESCE(SUM(CASE WHEN j.state = 'done' THEN j.cpu_seconds END), 0.0) "
             "FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id WHERE sj.sweep = ?1"));
  STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
  STORE_ASSIGN_OR_RETURN(row, s.Step());
  if (!row) return Status::Internal(m.path + ": progress: no row");
  SweepProgress p;
  p.pending = s.Int(0);
  p.running = s.Int(1);
  p.done = s.Int(2);
  p.failed = s.Int(3);
  p.episodes_stored = s.Int(4);
  p.cpu_seconds = s.Double(5);
  return p;
}

StatusOr<std::vector<CellCurve>> ResultsReader::CellCurves(const std::string& sweep,
                                                           Metric metric) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
  // The cells in first-membership order.
  // The cells in first-membership order, with the parameters of their first job (SQLite
  // takes a bare column from the row of the MIN).
  STORE_ASSIGN_OR_RETURN(
      order, m.db.Prepare("SELECT sj.cell, MIN(sj.position), j.params FROM sweep_jobs AS sj JOIN "
                          "jobs AS j ON j.id = sj.job_id WHERE sj.sweep = ?1 GROUP BY sj.cell "
                          "ORDER BY MIN(sj.position)"));
  STORE_RETURN_IF_ERROR(order.BindText(1, sweep));
  std::unordered_map<std::string, std::pair<size_t, std::string>> rank;  // cell → (rank, params)
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, order.Step());
    if (!row) break;
    rank.emplace(order.Text(0), std::make_pair(rank.size(), order.Text(2)));
  }
  const bool test = metric == Metric::kTest;
  const std::string stats = "(" + store::CurveStatsSelect("?1") + ")";
  const std::string sql =
      test ? "SELECT cell, episode, lambda, n_test, mean_test, stddev_test, ci95_test FROM " +
                 stats + " WHERE n_test > 0 ORDER BY cell, episode"
           : "SELECT cell, episode, lambda, n, mean, stddev, ci95 FROM " + stats +
                 " ORDER BY cell, episode";
  STORE_ASSIGN_OR_RETURN(s, m.db.Prepare(sql));
  STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
  std::vector<std::pair<size_t, CellCurve>> found;
  std::string last_cell;
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, s.Step());
    if (!row) break;
    std::string cell = s.Text(0);
    if (found.empty() || cell != last_cell) {
      CellCurve c;
      STORE_ASSIGN_OR_RETURN(values, ParseParamJson(cell, m.path + ": sweep " + sweep + ": cell"));
      c.cell = std::move(values);
      c.sweep = sweep;
      c.lambda = s.DoubleOrNan(2);
      auto it = rank.find(cell);
      if (it != rank.end()) {
        STORE_ASSIGN_OR_RETURN(
            params, ParseParamJson(it->second.second, m.path + ": sweep " + sweep + ": params"));
        c.params = std::move(params);
      }
      found.emplace_back(it == rank.end() ? rank.size() : it->second.first, std::move(c));
      last_cell = std::move(cell);
    }
    CurvePoint p;
    p.episode = s.Int(1);
    p.n = s.Int(3);
    p.mean = s.Double(4);
    p.ci95 = s.IsNull(6) ? 0.0 : s.Double(6);
    p.stddev = s.IsNull(5) ? 0.0 : s.Double(5);
    found.back().second.points.push_back(p);
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<CellCurve> out;
  out.reserve(found.size());
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

StatusOr<std::vector<JobValue>> ResultsReader::JobValues(const std::string& sweep,
                                                         const ValueRule& rule) {
  Impl& m = *impl_;
  if (rule.at_episode < 0 && rule.last < 1)
    return Status::InvalidArgument(m.path + ": last must be >= 1, got " +
                                   std::to_string(rule.last));
  STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
  const bool test = rule.metric == Metric::kTest;
  std::string value;
  if (rule.at_episode >= 0) {
    value = std::string("(SELECT c.") + (test ? "test_return" : "train_return") +
            " FROM curve_rows AS c WHERE c.job = j.key AND c.episode = ?2)";
  } else if (rule.from_start && !test) {  // the mean of the first ?2 episodes
    value =
        "(SELECT AVG(c.train_return) FROM curve_rows AS c WHERE c.job = j.key AND "
        "c.episode < ?2)";
  } else if (rule.from_start) {  // the mean of the first ?2 recorded test returns
    value =
        "(SELECT AVG(c.test_return) FROM curve_rows AS c WHERE c.job = j.key AND "
        "c.test_return IS NOT NULL AND c.episode <= (SELECT e.episode FROM curve_rows AS e "
        "WHERE e.job = j.key AND e.test_return IS NOT NULL ORDER BY e.episode "
        "LIMIT 1 OFFSET ?2 - 1))";
  } else if (!test) {
    value = store::FinalMeanExpr("?2");
  } else {  // the mean of the last ?2 recorded test returns (NULL when fewer)
    value =
        "(SELECT AVG(c.test_return) FROM curve_rows AS c WHERE c.job = j.key AND "
        "c.test_return IS NOT NULL AND c.episode >= (SELECT e.episode FROM curve_rows AS e "
        "WHERE e.job = j.key AND e.test_return IS NOT NULL ORDER BY e.episode DESC "
        "LIMIT 1 OFFSET ?2 - 1))";
  }
  STORE_ASSIGN_OR_RETURN(
      s, m.db.Prepare("SELECT sj.cell, j.lambda, j.seed, " + value + ", j.params, j.episodes" +
                      " FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id "
                      "WHERE sj.sweep = ?1 AND j.state = 'done' ORDER BY sj.position"));
  STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
  STORE_RETURN_IF_ERROR(s.BindInt(2, rule.at_episode >= 0 ? rule.at_episode : rule.last));
  std::vector<JobValue> out;
  std::string last_text, last_params_text;
  std::map<std::string, ParamValue> last_cell, last_params;
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, s.Step());
    if (!row) break;
    JobValue v;
    std::string text = s.Text(0);
    if (out.empty() || text != last_text) {
      STORE_ASSIGN_OR_RETURN(values, ParseParamJson(text, m.path + ": sweep " + sweep + ": cell"));
      last_cell = std::move(values);
      last_text = std::move(text);
    }
    std::string params_text = s.Text(4);
    if (out.empty() || params_text != last_params_text) {  // one parse per cell
      STORE_ASSIGN_OR_RETURN(values,
                             ParseParamJson(params_text, m.path + ": sweep " + sweep + ": params"));
      last_params = std::move(values);
      last_params_text = std::move(params_text);
    }
    v.sweep = sweep;
    v.cell = last_cell;
    v.params = last_params;
    v.episodes = s.Int(5);
    v.lambda = s.DoubleOrNan(1);
    v.seed = static_cast<uint64_t>(s.Int(2));
    v.value = s.DoubleOrNan(3);
    out.push_back(std::move(v));
  }
  return out;
}

Status ResultsReader::ExportCurves(const std::string& sweep,
                                   const std::function<Status(const ExportRow&)>& row) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
  STORE_ASSIGN_OR_RETURN(
      s, m.db.Prepare(
             "SELECT sj.job_id, j.seed, sj.cell, c.episode, c.train_return, "
             "c.test_return, c.steps, c.n_states, c.n_actions, j.params FROM sweep_jobs AS sj "
             "JOIN jobs AS j ON j.id = sj.job_id JOIN curve_rows AS c ON c.job = j.key "
             "WHERE sj.sweep = ?1 AND j.state = 'done' ORDER BY sj.position, c.episode"));
  STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
  ExportRow r;
  r.sweep = sweep;
  std::string params_text;
  for (;;) {
    STORE_ASSIGN_OR_RETURN(more, s.Step());
    if (!more) break;
    std::string id = s.Text(0);
    if (id != r.job_id) {
      r.job_id = std::move(id);
      r.seed = static_cast<uint64_t>(s.Int(1));
      STORE_ASSIGN_OR_RETURN(cell,
                             ParseParamJson(s.Text(2), m.path + ": job " + r.job_id + ": cell"));
      r.cell = std::move(cell);
      std::string text = s.Text(9);
      if (text != params_text) {  // one parse per cell: its jobs share their parameters
        STORE_ASSIGN_OR_RETURN(params,
                               ParseParamJson(text, m.path + ": job " + r.job_id + ": params"));
        r.params = std::move(params);
        params_text = std::move(text);
      }
    }
    r.stats.episode = s.Int(3);
    r.stats.train_return = s.Double(4);
    r.stats.test_return = s.DoubleOrNan(5);
    r.stats.steps = s.Int(6);
    r.stats.n_states = s.Int(7);
    r.stats.n_actions = s.Int(8);
    Status st = row(r);
    if (!st.ok()) return st;
  }
  return Status::Ok();
}

}  // namespace dpw
