// ResultsStore::MeanCurves: every cell's mean curve in one pass over its done jobs' rows,
// in key order (the curve_stats view's numbers without its GROUP BY over every row), read
// in parallel ranges where there are cores to spare.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <unordered_map>
#include <utility>
#include <vector>

#include "coordinator/store/results_store.h"
#include "coordinator/store/sqlite_handle.h"
#include "coordinator/store/store_impl.h"
#include "coordinator/store/student_t.h"

namespace dpw {
namespace {

// Running sums of one cell × episode, for the view's one-pass statistics.
struct Sums {
  int64_t n = 0;
  double sum = 0.0, sum2 = 0.0;
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  void Add(double x) {
    ++n;
    sum += x;
    sum2 += x * x;
    min = std::min(min, x);
    max = std::max(max, x);
  }
};

// The t95 factor by degrees of freedom, each computed once (the quantile takes Newton
// steps on the incomplete beta function: per point it was a tenth of the whole pass).
class T95Memo {
 public:
  double operator()(int64_t df) {
    if (df > store::kT95MaxDf) return store::kZ975;
    const size_t i = static_cast<size_t>(df);
    if (i >= t_.size()) t_.resize(i + 1, -1.0);
    if (t_[i] < 0) t_[i] = store::StudentT95(static_cast<int>(df));
    return t_[i];
  }

 private:
  std::vector<double> t_;
};

// Holds a read transaction open for its life when the connection has none, so that every
// statement of one MeanCurves reads the same snapshot and takes the file's locks once.
class ReadSnapshot {
 public:
  explicit ReadSnapshot(const store::Db& db) : db_(db) {}
  ~ReadSnapshot() {
    if (began_) (void)db_.Exec("COMMIT");
  }
  ReadSnapshot(const ReadSnapshot&) = delete;
  ReadSnapshot& operator=(const ReadSnapshot&) = delete;
  Status Begin() {
    if (!db_.autocommit()) return Status::Ok();
    STORE_RETURN_IF_ERROR(db_.Exec("BEGIN"));
    began_ = true;
    return Status::Ok();
  }
  // True when it opened the transaction (none was open on the connection).
  bool began() const { return began_; }

 private:
  const store::Db& db_;
  bool began_ = false;
};

// Returns the point of `s` as curve_stats computes it: stddev by Σx² − (Σx)²/n, exactly
// 0 when every value is equal; ci95 the Student t half-width (0 for one value).
CurvePoint PointOf(int64_t episode, const Sums& s, T95Memo& t95) {
  CurvePoint p;
  p.episode = episode;
  p.n = s.n;
  p.mean = s.sum / static_cast<double>(s.n);
  if (s.n > 1 && s.min != s.max) {
    const double n = static_cast<double>(s.n);
    p.stddev = std::sqrt(std::max(0.0, (s.sum2 - s.sum * s.sum / n) / (n - 1)));
  }
  if (s.n > 1) {
    p.ci95 = t95(s.n - 1) * p.stddev / std::sqrt(static_cast<double>(s.n));
  }
  return p;
}

// The done jobs to read: (key, cell index), in key order.
using JobCells = std::vector<std::pair<int64_t, size_t>>;
// Per cell, per episode.
using CellSums = std::vector<std::vector<Sums>>;

// Adds the rows of `metric` of jobs [begin, end) of `jobs` to `*sums`, read through `db`.
Status ScanRows(const store::Db& db, const JobCells& jobs, size_t begin, size_t end, Metric metric,
                CellSums* sums) {
  const bool test = metric == Metric::kTest;
  STORE_ASSIGN_OR_RETURN(
      rows_q, db.Prepare(test ? "SELECT episode, test_return FROM curve_rows WHERE job = ?1 "
                                "AND test_return IS NOT NULL"
                              : "SELECT episode, train_return FROM curve_rows WHERE job = ?1"));
  for (size_t j = begin; j < end; ++j) {
    STORE_RETURN_IF_ERROR(rows_q.BindInt(1, jobs[j].first));
    store::ResetOnExit reset(rows_q);
    std::vector<Sums>& s = (*sums)[jobs[j].second];
    for (;;) {
      STORE_ASSIGN_OR_RETURN(row, rows_q.Step());
      if (!row) break;
      const int64_t e = rows_q.Int(0);
      if (e < 0) continue;
      if (static_cast<size_t>(e) >= s.size()) s.resize(static_cast<size_t>(e) + 1);
      s[static_cast<size_t>(e)].Add(rows_q.Double(1));
    }
  }
  return Status::Ok();
}

// Like ScanRows, on a read-only connection of its own to the file at `path`.
Status ScanRowsApart(const std::string& path, const JobCells& jobs, size_t begin, size_t end,
                     Metric metric, CellSums* sums) {
  STORE_ASSIGN_OR_RETURN(db, store::Db::Open(path, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX));
  if (const int rc = sqlite3_busy_timeout(db.get(), store::kBusyTimeoutMs); rc != SQLITE_OK)
    return db.Error(rc, "busy_timeout");
  ReadSnapshot snapshot(db);
  STORE_RETURN_IF_ERROR(snapshot.Begin());
  return ScanRows(db, jobs, begin, end, metric, sums);
}

// Adds `from` into `into`: the same statistics as one pass, summed in another order.
void Merge(const CellSums& from, CellSums* into) {
  for (size_t c = 0; c < from.size(); ++c) {
    std::vector<Sums>& to = (*into)[c];
    if (from[c].size() > to.size()) to.resize(from[c].size());
    for (size_t e = 0; e < from[c].size(); ++e) {
      const Sums& f = from[c][e];
      Sums& t = to[e];
      t.n += f.n;
      t.sum += f.sum;
      t.sum2 += f.sum2;
      t.min = std::min(t.min, f.min);
      t.max = std::max(t.max, f.max);
    }
  }
}

// Jobs per thread below which the rows are read in the calling thread only.
constexpr size_t kMinJobsPerThread = 256;
constexpr size_t kMaxThreads = 4;

}  // namespace

StatusOr<std::vector<CellCurve>> ResultsStore::MeanCurves(const std::string& sweep, Metric metric) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
  // One read transaction (short: ~0.1 s on 1.2 M rows) instead of one per statement.
  ReadSnapshot snapshot(m.db);
  STORE_RETURN_IF_ERROR(snapshot.Begin());
  // The cells in first-membership order, with their λ.
  STORE_ASSIGN_OR_RETURN(
      cells_q, m.db.Prepare("SELECT sj.cell, MIN(sj.position), MIN(j.lambda) FROM sweep_jobs AS sj "
                            "JOIN jobs AS j ON j.id = sj.job_id WHERE sj.sweep = ?1 "
                            "GROUP BY sj.cell ORDER BY 2"));
  STORE_RETURN_IF_ERROR(cells_q.BindText(1, sweep));
  std::vector<CellCurve> cells;
  std::unordered_map<std::string, size_t> index;
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, cells_q.Step());
    if (!row) break;
    CellCurve c;
    const std::string text = cells_q.Text(0);
    STORE_ASSIGN_OR_RETURN(values,
                           store::ParseParamJson(text, m.path + ": sweep " + sweep + ": cell"));
    c.cell = std::move(values);
    c.lambda = cells_q.DoubleOrNan(2);
    index.emplace(text, cells.size());
    cells.push_back(std::move(c));
  }
  // The done jobs, by key (the order of their rows in curve_rows).
  STORE_ASSIGN_OR_RETURN(
      jobs_q, m.db.Prepare("SELECT j.key, sj.cell FROM sweep_jobs AS sj JOIN jobs AS j "
                           "ON j.id = sj.job_id WHERE sj.sweep = ?1 AND j.state = 'done' "
                           "ORDER BY j.key"));
  STORE_RETURN_IF_ERROR(jobs_q.BindText(1, sweep));
  std::vector<std::pair<int64_t, size_t>> jobs;
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, jobs_q.Step());
    if (!row) break;
    auto it = index.find(jobs_q.Text(1));
    if (it != index.end()) jobs.emplace_back(jobs_q.Int(0), it->second);
  }
  // The rows, 1.2 M on a 4 000-job sweep, are most of the cost (SQLite's ~0.1 µs a row):
  // with cores to spare, contiguous ranges of jobs are read on connections of their own in
  // parallel. Their snapshots may be later than this one's, which only matters for a done
  // job rerun meanwhile (its rows are replaced): the next answer is right again.
  const bool file = !m.snapshot && snapshot.began() && !m.path.empty() && m.path != ":memory:";
  size_t threads = file ? std::min<size_t>({std::max(1u, std::thread::hardware_concurrency()),
                                            kMaxThreads, jobs.size() / kMinJobsPerThread})
                        : 1;
  threads = std::max<size_t>(threads, 1);
  std::vector<CellSums> part(threads, CellSums(cells.size()));
  std::vector<Status> status(threads);
  std::vector<std::thread> helpers;
  const auto bound = [&](size_t t) { return jobs.size() * t / threads; };
  for (size_t t = 1; t < threads; ++t)
    helpers.emplace_back([&, t] {
      status[t] = ScanRowsApart(m.path, jobs, bound(t), bound(t + 1), metric, &part[t]);
    });
  status[0] = ScanRows(m.db, jobs, 0, bound(1), metric, &part[0]);
  for (auto& h : helpers) h.join();
  for (const Status& st : status) STORE_RETURN_IF_ERROR(st);
  CellSums& sums = part[0];
  for (size_t t = 1; t < threads; ++t) Merge(part[t], &sums);
  std::vector<CellCurve> out;
  T95Memo t95;
  for (size_t c = 0; c < cells.size(); ++c) {
    for (size_t e = 0; e < sums[c].size(); ++e)
      if (sums[c][e].n > 0)
        cells[c].points.push_back(PointOf(static_cast<int64_t>(e), sums[c][e], t95));
    if (!cells[c].points.empty()) out.push_back(std::move(cells[c]));
  }
  return out;
}

}  // namespace dpw
