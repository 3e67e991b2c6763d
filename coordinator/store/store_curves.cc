// ResultsStore::MeanCurves: every cell's mean curve in one pass over its done jobs' rows,
// in key order (the curve_stats view's numbers without its GROUP BY over every row), read
// in parallel ranges where there are cores to spare. ResultsStore::CellResults: every
// cell's final performance in one pass over the sweep's members (the cell_final view's
// numbers without its two GROUP BYs over every member).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <thread>
#include <unordered_map>
#include <utility>
#include <vector>

#include "coordinator/stats/cell_stats.h"
#include "coordinator/store/results_store.h"
#include "coordinator/store/schema.h"
#include "coordinator/store/sqlite_handle.h"
#include "coordinator/store/store_impl.h"

namespace dpw {
namespace {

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

// Returns the point of `s` as curve_stats computes it (stats::FinishCell; `s` has values).
CurvePoint PointOf(int64_t episode, const stats::OnePassSums& s, stats::T95Cache& t95) {
  const stats::CellStats c = stats::FinishCell(s, t95);
  CurvePoint p;
  p.episode = episode;
  p.n = c.n;
  p.mean = c.mean;
  p.stddev = c.stddev;
  p.ci95 = c.ci95;
  return p;
}

// The done jobs to read: (key, cell index), in key order.
using JobCells = std::vector<std::pair<int64_t, size_t>>;
// Per cell, per episode.
using CellSums = std::vector<std::vector<stats::OnePassSums>>;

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
    std::vector<stats::OnePassSums>& s = (*sums)[jobs[j].second];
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
    std::vector<stats::OnePassSums>& to = (*into)[c];
    if (from[c].size() > to.size()) to.resize(from[c].size());
    for (size_t e = 0; e < from[c].size(); ++e) to[e].Merge(from[c][e]);
  }
}

// One cell of CellResults, aggregated as the cell_final view aggregates its members.
struct CellFinalSums {
  int64_t first_position = std::numeric_limits<int64_t>::max();
  int64_t rep = std::numeric_limits<int64_t>::max();  // the lowest job key
  int64_t episodes = std::numeric_limits<int64_t>::min();
  stats::OnePassSums x, y;  // of the done jobs' final means, last test returns
};

// A job id as 128 bits: JobId's 32 lowercase hex digits, most significant first.
struct Id128 {
  uint64_t hi = 0, lo = 0;
  bool operator==(const Id128& o) const { return hi == o.hi && lo == o.lo; }
  // The order of the ids' text.
  bool operator<(const Id128& o) const { return hi != o.hi ? hi < o.hi : lo < o.lo; }
};

// The value of each lowercase hex digit, 16 for any other byte.
constexpr std::array<uint8_t, 256> kHexValue = [] {
  std::array<uint8_t, 256> v{};
  for (auto& x : v) x = 16;
  for (int c = 0; c < 10; ++c) v['0' + c] = static_cast<uint8_t>(c);
  for (int c = 0; c < 6; ++c) v['a' + c] = static_cast<uint8_t>(10 + c);
  return v;
}();

// Sets `*out` from job id `id`; false when `id` is not 32 lowercase hex digits.
bool ParseId128(std::string_view id, Id128* out) {
  if (id.size() != 32) return false;
  uint64_t half[2] = {0, 0};
  uint8_t bad = 0;
  for (size_t h = 0; h < 2; ++h)
    for (size_t i = 16 * h; i < 16 * h + 16; ++i) {
      const uint8_t d = kHexValue[static_cast<unsigned char>(id[i])];
      bad |= d;
      half[h] = half[h] << 4 | (d & 0xf);
    }
  if (bad & 16) return false;
  out->hi = half[0];
  out->lo = half[1];
  return true;
}

// Returns the text of `id` (32 lowercase hex digits).
std::string IdText(const Id128& id) {
  static const char kHex[] = "0123456789abcdef";
  std::string s(32, '0');
  for (size_t i = 0; i < 16; ++i) {
    s[15 - i] = kHex[(id.hi >> (4 * i)) & 0xf];
    s[31 - i] = kHex[(id.lo >> (4 * i)) & 0xf];
  }
  return s;
}

// A member of a sweep, for CellResults: its cell (index) and position.
struct Member {
  int64_t position = 0;
  uint32_t cell = 0;
};

// The members of one sweep by job id, for CellResults: an open-addressing table of the
// ids' 128 bits (no allocation per member: a 10^6-job sweep's map of strings was a third
// of CellResults' time), and a map for any id of another form. The callers prefetch a
// row's slot and look it up a row later, while SQLite steps: the table is far larger
// than the caches, and those misses were the rest of that third.
class MemberTable {
 public:
  // An empty table with room for `n` members before it grows.
  explicit MemberTable(size_t n) { Resize(n); }
  // Starts loading the slot of `k` into the cache.
  void Prefetch(const Id128& k) const { __builtin_prefetch(&slots_[Home(k)]); }
  // Adds member `k` (ids are unique within a sweep: a second add is ignored).
  void Add(const Id128& k, const Member& m) {
    if (2 * (size_ + 1) > slots_.size()) Resize(size_ + 1);
    Slot* s = Probe(k);
    if (s->used) return;
    *s = Slot{k, m.position, m.cell, 1};
    ++size_;
  }
  // Adds member `id`, an id of another form than 32 hex digits.
  void AddOther(std::string_view id, const Member& m) { other_.emplace(std::string(id), m); }
  // Sets `*m` to member `k`; false when the sweep has none.
  bool Find(const Id128& k, Member* m) const {
    const Slot* s = Probe(k);
    if (!s->used) return false;
    *m = Member{s->position, s->cell};
    return true;
  }
  // Sets `*m` to member `id` (of another form); false when the sweep has none.
  bool FindOther(std::string_view id, Member* m) const {
    if (other_.empty()) return false;
    auto it = other_.find(std::string(id));
    if (it == other_.end()) return false;
    *m = it->second;
    return true;
  }
  // Returns the number of members.
  size_t size() const { return size_ + other_.size(); }
  // Calls `f(id, member)` for every member, in no particular order.
  template <typename F>
  void ForEach(F&& f) const {
    for (const Slot& s : slots_)
      if (s.used) f(IdText(s.id), Member{s.position, s.cell});
    for (const auto& [id, m] : other_) f(id, m);
  }

 private:
  struct Slot {  // 32 bytes: two to a cache line
    Id128 id;
    int64_t position = 0;
    uint32_t cell = 0;
    uint32_t used = 0;
  };
  // The ids are hashes already (FNV-1a): a multiplication spreads them over the table.
  size_t Home(const Id128& k) const {
    return static_cast<size_t>(((k.hi ^ k.lo) * 0x9e3779b97f4a7c15ull) >> shift_);
  }
  // Returns the slot of `k`, or the free slot where it would go (the table is at most
  // half full).
  const Slot* Probe(const Id128& k) const {
    const size_t mask = slots_.size() - 1;
    for (size_t i = Home(k);; i = (i + 1) & mask) {
      const Slot& s = slots_[i];
      if (!s.used || s.id == k) return &s;
    }
  }
  Slot* Probe(const Id128& k) {
    return const_cast<Slot*>(static_cast<const MemberTable*>(this)->Probe(k));
  }
  // Makes room for `n` members at most half full, keeping those there.
  void Resize(size_t n) {
    size_t cap = 16;
    int bits = 4;
    while (cap < 2 * n) {
      cap *= 2;
      ++bits;
    }
    if (cap <= slots_.size()) return;
    std::vector<Slot> old(cap);
    old.swap(slots_);
    shift_ = 64 - bits;
    for (const Slot& s : old)
      if (s.used) *Probe(s.id) = s;
  }
  std::vector<Slot> slots_;
  int shift_ = 60;
  size_t size_ = 0;
  std::unordered_map<std::string, Member> other_;
};

// A done member's final mean train return and last test return, for CellResults. `id`
// is its job id's 128 bits; `other` indexes its id when of another form (else -1).
struct DoneJob {
  Id128 id;
  uint32_t cell = 0;
  int32_t other = -1;
  bool has_final_mean = false, has_final_test = false;
  double final_mean = 0.0, final_test = 0.0;
};

// CellResults reads the whole jobs table (in file order) rather than looking up each
// member's job by id when the table has at most this many jobs per member: a random
// lookup costs ~4× a row of the scan (~2 µs against ~0.5 µs on a 10^6-job DB).
constexpr double kScanJobsPerMember = 4.0;

// Jobs per thread below which the rows are read in the calling thread only.
constexpr size_t kMinJobsPerThread = 256;
constexpr size_t kMaxThreads = 4;

// A sweep's members, for CellResults: the cells' JSON by index, the members by job id.
struct SweepMembers {
  std::vector<std::string> texts;
  MemberTable table{0};
};

// Reads the members of `sweep` into `*out`: in position order, sweep_jobs' rows are read in
// file order (the view's join reads them by job id, at random: most of its time on a big
// sweep). `what` names the sweep in errors.
Status ReadMembers(const store::Db& db, const std::string& sweep, const std::string& what,
                   SweepMembers* out) {
  // Sized by the sweep's job count (a count of its members would read them all once more;
  // the table grows past 4 M).
  STORE_ASSIGN_OR_RETURN(n_jobs_q, db.Prepare("SELECT n_jobs FROM sweeps WHERE name = ?1"));
  STORE_RETURN_IF_ERROR(n_jobs_q.BindText(1, sweep));
  STORE_ASSIGN_OR_RETURN(has_n_jobs, n_jobs_q.Step());
  out->table = MemberTable(
      has_n_jobs ? static_cast<size_t>(std::clamp<int64_t>(n_jobs_q.Int(0), 0, 1 << 22)) : 0);
  n_jobs_q.Reset();
  STORE_ASSIGN_OR_RETURN(
      member_q, db.Prepare("SELECT job_id, position, cell FROM sweep_jobs WHERE sweep = ?1 "
                           "ORDER BY position"));
  STORE_RETURN_IF_ERROR(member_q.BindText(1, sweep));
  store::ResetOnExit reset(member_q);
  std::vector<std::string>& texts = out->texts;
  MemberTable& members = out->table;
  std::unordered_map<std::string, size_t> cell_index;
  std::string last_text;
  size_t last_cell = 0;
  bool pending = false;  // the previous row's member, added after this row's prefetch
  Id128 pending_id;
  Member pending_member;
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, member_q.Step());
    if (!row) break;
    const std::string_view text = member_q.TextView(2);
    if (texts.empty() || text != last_text) {  // a sweep's members come cell by cell
      last_text.assign(text);
      auto it = cell_index.emplace(last_text, texts.size()).first;
      if (it->second == texts.size()) {
        if (texts.size() == std::numeric_limits<uint32_t>::max())
          return Status::InvalidArgument(what + ": too many cells");
        texts.push_back(last_text);
      }
      last_cell = it->second;
    }
    const Member member{member_q.Int(1), static_cast<uint32_t>(last_cell)};
    Id128 id;
    if (!ParseId128(member_q.TextView(0), &id)) {
      members.AddOther(member_q.TextView(0), member);
      continue;
    }
    members.Prefetch(id);
    if (pending) members.Add(pending_id, pending_member);
    pending = true;
    pending_id = id;
    pending_member = member;
  }
  if (pending) members.Add(pending_id, pending_member);
  return Status::Ok();
}

// The member jobs of one sweep as CellResults reads them: each cell's first position,
// representative and episodes, and the done members' final values (by `final_q`, of
// FinalMeanExpr(?2) and FinalTestExpr for job key ?1).
class CellFinalReader {
 public:
  // Reads with `final_q` over `window` episodes, for `n_cells` cells; `what` names the
  // sweep in errors.
  CellFinalReader(store::Stmt& final_q, int64_t window, const std::string& what, size_t n_cells)
      : final_q_(final_q), window_(window), what_(what), cells(n_cells) {}

  // Adds member job `key` to its cell: job id `hex` (nullptr: parsed from `text`).
  Status Add(const Id128* hex, std::string_view text, const Member& member, int64_t key,
             int64_t episodes, bool is_done) {
    CellFinalSums& c = cells[member.cell];
    c.first_position = std::min(c.first_position, member.position);
    c.rep = std::min(c.rep, key);
    c.episodes = std::max(c.episodes, episodes);
    if (!is_done) return Status::Ok();
    STORE_RETURN_IF_ERROR(final_q_.BindInt(1, key));
    STORE_RETURN_IF_ERROR(final_q_.BindInt(2, window_));
    store::ResetOnExit reset(final_q_);  // and clears the bindings
    STORE_ASSIGN_OR_RETURN(row, final_q_.Step());
    if (!row)
      return Status::Internal(what_ + ": job " + (hex ? IdText(*hex) : std::string(text)) +
                              ": no final row");
    DoneJob d;
    if (hex) {
      d.id = *hex;
    } else if (!ParseId128(text, &d.id)) {
      if (other_ids.size() == static_cast<size_t>(std::numeric_limits<int32_t>::max()))
        return Status::InvalidArgument(what_ + ": too many job ids of another form");
      d.other = static_cast<int32_t>(other_ids.size());
      other_ids.emplace_back(text);
    }
    d.cell = member.cell;
    d.has_final_mean = !final_q_.IsNull(0);
    d.final_mean = final_q_.Double(0);
    d.has_final_test = !final_q_.IsNull(1);
    d.final_test = final_q_.Double(1);
    done.push_back(d);
    return Status::Ok();
  }

 private:
  store::Stmt& final_q_;
  const int64_t window_;
  const std::string& what_;

 public:
  std::vector<CellFinalSums> cells;    // by cell index
  std::vector<DoneJob> done;           // the done members, in reading order
  std::vector<std::string> other_ids;  // the done jobs' ids of another form than 32 hex digits
};

// Adds every job of `db` that is a member in `members` to `*r`, reading the jobs table in
// file order (a job row looked up a row later, after its slot's prefetch).
Status ScanJobs(const store::Db& db, const MemberTable& members, CellFinalReader* r) {
  STORE_ASSIGN_OR_RETURN(jobs_q, db.Prepare("SELECT id, key, episodes, state = 'done' FROM jobs"));
  store::ResetOnExit reset(jobs_q);
  struct Row {  // a job row of 32-hex-digit id, looked up a row later
    Id128 id;
    int64_t key, episodes;
    bool done;
  };
  bool pending = false;
  Row last{};
  const auto look_up = [&](const Row& row) -> Status {
    Member member;
    if (!members.Find(row.id, &member)) return Status::Ok();
    return r->Add(&row.id, {}, member, row.key, row.episodes, row.done);
  };
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, jobs_q.Step());
    if (!row) break;
    const std::string_view text = jobs_q.TextView(0);
    Row j{Id128{}, jobs_q.Int(1), jobs_q.Int(2), jobs_q.Int(3) != 0};
    if (!ParseId128(text, &j.id)) {
      Member member;
      if (members.FindOther(text, &member))
        STORE_RETURN_IF_ERROR(r->Add(nullptr, text, member, j.key, j.episodes, j.done));
      continue;
    }
    members.Prefetch(j.id);
    if (pending) STORE_RETURN_IF_ERROR(look_up(last));
    pending = true;
    last = j;
  }
  if (pending) STORE_RETURN_IF_ERROR(look_up(last));
  return Status::Ok();
}

// Adds each member of `members` to `*r`, looking its job up by id (a membership without
// its job is not in the view's join: left out).
Status LookUpJobs(const store::Db& db, const MemberTable& members, CellFinalReader* r) {
  STORE_ASSIGN_OR_RETURN(
      job_q, db.Prepare("SELECT key, episodes, state = 'done' FROM jobs WHERE id = ?1"));
  Status st;
  members.ForEach([&](const std::string& id, const Member& member) {
    if (!st.ok()) return;
    st = [&]() -> Status {
      STORE_RETURN_IF_ERROR(job_q.BindText(1, id));
      store::ResetOnExit reset(job_q);
      STORE_ASSIGN_OR_RETURN(row, job_q.Step());
      if (!row) return Status::Ok();
      return r->Add(nullptr, id, member, job_q.Int(0), job_q.Int(1), job_q.Int(2) != 0);
    }();
  });
  return st;
}

// Sorts `*done` in the view's order of summation: by job id (its inner GROUP BY's), the
// text of ids of another form being `other_ids`.
void SortById(const std::vector<std::string>& other_ids, std::vector<DoneJob>* done) {
  if (other_ids.empty()) {
    std::sort(done->begin(), done->end(),
              [](const DoneJob& a, const DoneJob& b) { return a.id < b.id; });
    return;
  }
  std::vector<std::string> text(done->size());  // by the ids' text
  std::vector<size_t> by_id(done->size());
  for (size_t k = 0; k < done->size(); ++k) {
    const DoneJob& d = (*done)[k];
    text[k] = d.other >= 0 ? other_ids[static_cast<size_t>(d.other)] : IdText(d.id);
    by_id[k] = k;
  }
  std::sort(by_id.begin(), by_id.end(), [&](size_t a, size_t b) { return text[a] < text[b]; });
  std::vector<DoneJob> sorted;
  sorted.reserve(done->size());
  for (size_t k : by_id) sorted.push_back((*done)[k]);
  done->swap(sorted);
}

// Aggregates the done jobs of `*r` into their cells' sums, in the view's order (by job id).
void AggregateFinals(CellFinalReader* r) {
  SortById(r->other_ids, &r->done);
  for (const DoneJob& d : r->done) {
    if (d.has_final_mean) r->cells[d.cell].x.Add(d.final_mean);
    if (d.has_final_test) r->cells[d.cell].y.Add(d.final_test);
  }
}

// Returns the cells of `cells` (JSON `texts`) with a job, by first position, finished
// into CellResults' rows: the parameters of their representative jobs read from `db`.
StatusOr<std::vector<CellResult>> FinishCells(const store::Db& db, const std::string& sweep,
                                              const std::string& what,
                                              const std::vector<std::string>& texts,
                                              const std::vector<CellFinalSums>& cells) {
  std::vector<size_t> order;  // the cells with a job, by first position
  for (size_t c = 0; c < cells.size(); ++c)
    if (cells[c].rep != std::numeric_limits<int64_t>::max()) order.push_back(c);
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return cells[a].first_position < cells[b].first_position; });
  STORE_ASSIGN_OR_RETURN(params_q, db.Prepare("SELECT params FROM jobs WHERE key = ?1"));
  std::vector<CellResult> out;
  out.reserve(order.size());
  stats::T95Cache t95;
  for (size_t c : order) {
    const CellFinalSums& a = cells[c];
    CellResult r;
    r.sweep = sweep;
    STORE_ASSIGN_OR_RETURN(cell, store::ParseParamJson(texts[c], what + ": cell"));
    r.cell = std::move(cell);
    STORE_RETURN_IF_ERROR(params_q.BindInt(1, a.rep));
    store::ResetOnExit reset(params_q);
    STORE_ASSIGN_OR_RETURN(row, params_q.Step());
    if (!row)
      return Status::Internal(what + ": cell " + texts[c] + ": job key " + std::to_string(a.rep) +
                              " vanished");
    STORE_ASSIGN_OR_RETURN(params, store::ParseParamJson(params_q.Text(0), what + ": params"));
    r.params = std::move(params);
    r.episodes = a.episodes;
    const stats::CellStats x = stats::FinishCell(a.x, t95), y = stats::FinishCell(a.y, t95);
    r.seeds_done = x.n;
    r.n_test = y.n;
    r.mean = x.mean;
    r.stddev = x.stddev;
    r.ci95 = x.ci95;
    r.mean_test = y.mean;
    r.stddev_test = y.stddev;
    r.ci95_test = y.ci95;
    out.push_back(std::move(r));
  }
  return out;
}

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
  stats::T95Cache t95;
  for (size_t c = 0; c < cells.size(); ++c) {
    for (size_t e = 0; e < sums[c].size(); ++e)
      if (sums[c][e].n > 0)
        cells[c].points.push_back(PointOf(static_cast<int64_t>(e), sums[c][e], t95));
    if (!cells[c].points.empty()) out.push_back(std::move(cells[c]));
  }
  return out;
}

StatusOr<std::vector<CellResult>> ResultsStore::CellResults(const std::string& sweep,
                                                            int64_t window) {
  Impl& m = *impl_;
  if (window < 1)
    return Status::InvalidArgument(m.path + ": window must be >= 1, got " + std::to_string(window));
  STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
  const std::string what = m.path + ": sweep " + sweep;
  ReadSnapshot snapshot(m.db);
  STORE_RETURN_IF_ERROR(snapshot.Begin());
  SweepMembers members;
  STORE_RETURN_IF_ERROR(ReadMembers(m.db, sweep, what, &members));
  // Each member's job: all jobs read in file order when the sweep holds a fair part of
  // them, else each member's looked up by id.
  STORE_ASSIGN_OR_RETURN(max_key, m.db.QueryInt("SELECT COALESCE(MAX(key), 0) FROM jobs"));
  const bool scan =
      static_cast<double>(max_key) <=
      kScanJobsPerMember * static_cast<double>(std::max<size_t>(members.table.size(), 1));
  STORE_ASSIGN_OR_RETURN(
      final_q, m.db.Prepare("SELECT " + store::FinalMeanExpr("?2") + ", " + store::FinalTestExpr() +
                            " FROM jobs AS j WHERE j.key = ?1"));
  CellFinalReader reader(final_q, window, what, members.texts.size());
  STORE_RETURN_IF_ERROR(scan ? ScanJobs(m.db, members.table, &reader)
                             : LookUpJobs(m.db, members.table, &reader));
  AggregateFinals(&reader);
  return FinishCells(m.db, sweep, what, members.texts, reader.cells);
}

}  // namespace dpw
