#include "coordinator/store/results_store.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <unordered_map>
#include <utility>

#include "common/job_id.h"
#include "coordinator/store/schema.h"
#include "coordinator/store/sqlite_handle.h"
#include "coordinator/store/student_t.h"

namespace dpw {

using store::Db;
using store::ResetOnExit;
using store::Stmt;

namespace {

// Rows per multi-row curve INSERT; the remainder goes row by row.
constexpr size_t kCurveBatchRows = 100;
// MaybeFlush() commits a transaction older than this or with more statements.
constexpr auto kMaxTransactionAge = std::chrono::milliseconds(100);
constexpr int64_t kMaxTransactionStatements = 5000;
constexpr int kBusyTimeoutMs = 5000;

// SQL of the current time as ISO-8601 UTC with milliseconds.
#define STORE_SQL_NOW "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')"

#define STORE_RETURN_IF_ERROR(expr) \
  do {                              \
    ::dpw::Status _st = (expr);     \
    if (!_st.ok()) return _st;      \
  } while (0)

#define STORE_ASSIGN_OR_RETURN(lhs, expr)       \
  auto lhs##_or = (expr);                       \
  if (!lhs##_or.ok()) return lhs##_or.status(); \
  auto lhs = std::move(lhs##_or).value()

bool IsFinalSweepState(const std::string& s) {
  return s == "done" || s == "failed" || s == "interrupted";
}

bool ParseJobState(const std::string& s, JobState* out) {
  if (s == "pending")
    *out = JobState::kPending;
  else if (s == "running")
    *out = JobState::kRunning;
  else if (s == "done")
    *out = JobState::kDone;
  else if (s == "failed")
    *out = JobState::kFailed;
  else
    return false;
  return true;
}

nlohmann::json ToJson(const std::map<std::string, ParamValue>& values) {
  nlohmann::json o = nlohmann::json::object();
  for (const auto& [name, v] : values) {
    if (const auto* i = std::get_if<int64_t>(&v))
      o[name] = *i;
    else if (const auto* d = std::get_if<double>(&v))
      o[name] = *d;
    else
      o[name] = std::get<std::string>(v);
  }
  return o;
}

// Returns `values` as a canonical JSON object: keys sorted, integers as integers, reals
// in their shortest round-trip form, no whitespace.
StatusOr<std::string> CanonicalJson(const std::map<std::string, ParamValue>& values) {
  try {
    return ToJson(values).dump(-1, ' ', false, nlohmann::json::error_handler_t::strict);
  } catch (const std::exception& e) {
    return Status::InvalidArgument(std::string("parameter values: ") + e.what());
  }
}

// Parses a JSON object of parameter values; Corruption naming `what` when malformed.
StatusOr<std::map<std::string, ParamValue>> ParseParamJson(const std::string& text,
                                                           const std::string& what) {
  std::map<std::string, ParamValue> out;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (!j.is_object()) return Status::Corruption(what + ": not a JSON object");
    for (auto it = j.begin(); it != j.end(); ++it) {
      const nlohmann::json& v = it.value();
      if (v.is_number_unsigned()) {
        const uint64_t u = v.get<uint64_t>();
        if (u > static_cast<uint64_t>(std::numeric_limits<int64_t>::max()))
          return Status::Corruption(what + ": " + it.key() + ": integer out of range");
        out[it.key()] = static_cast<int64_t>(u);
      } else if (v.is_number_integer()) {
        out[it.key()] = v.get<int64_t>();
      } else if (v.is_number_float()) {
        out[it.key()] = v.get<double>();
      } else if (v.is_string()) {
        out[it.key()] = v.get<std::string>();
      } else {
        return Status::Corruption(what + ": " + it.key() + ": not a number or string");
      }
    }
  } catch (const std::exception& e) {
    return Status::Corruption(what + ": " + e.what());
  }
  return out;
}

Status BindParam(Stmt& s, int i, const ParamValue& v) {
  if (const auto* n = std::get_if<int64_t>(&v)) return s.BindInt(i, *n);
  if (const auto* d = std::get_if<double>(&v)) return s.BindDouble(i, *d);
  return s.BindText(i, std::get<std::string>(v));
}

std::string CurveInsertSql(size_t rows) {
  std::string sql =
      "INSERT INTO curve_rows(job, episode, train_return, test_return, steps, n_states, "
      "n_actions) VALUES ";
  for (size_t r = 0; r < rows; ++r) {
    const size_t b = 2 + 6 * r;
    sql += r ? ", (?1" : "(?1";
    for (size_t k = 0; k < 6; ++k) sql += ", ?" + std::to_string(b + k);
    sql += ")";
  }
  return sql;
}

Status BindEpisode(Stmt& s, int base, const EpisodeStats& e) {
  STORE_RETURN_IF_ERROR(s.BindInt(base, e.episode));
  STORE_RETURN_IF_ERROR(s.BindDouble(base + 1, e.train_return));
  STORE_RETURN_IF_ERROR(e.has_test() ? s.BindDouble(base + 2, e.test_return)
                                     : s.BindNull(base + 2));
  STORE_RETURN_IF_ERROR(s.BindInt(base + 3, e.steps));
  STORE_RETURN_IF_ERROR(s.BindInt(base + 4, e.n_states));
  return s.BindInt(base + 5, e.n_actions);
}

// Reads PRAGMA application_id, user_version and the number of schema objects.
struct FileFacts {
  int64_t application_id = 0;
  int64_t user_version = 0;
  int64_t objects = 0;
};

StatusOr<FileFacts> ReadFacts(const Db& db) {
  FileFacts f;
  auto app = db.QueryInt("PRAGMA application_id");
  if (!app.ok()) return app.status();
  f.application_id = *app;
  auto uv = db.QueryInt("PRAGMA user_version");
  if (!uv.ok()) return uv.status();
  f.user_version = *uv;
  auto n = db.QueryInt("SELECT count(*) FROM sqlite_master");
  if (!n.ok()) return n.status();
  f.objects = *n;
  return f;
}

// Returns the error for facts that this build must refuse; ok otherwise.
Status CheckFacts(const std::string& path, const FileFacts& f) {
  if (f.objects > 0 && f.application_id != kStoreApplicationId)
    return Status::Corruption(path + ": not a dpwsweep results DB");
  if (f.application_id == kStoreApplicationId && f.user_version > kStoreSchemaVersion)
    return Status::Corruption(path + ": schema version " + std::to_string(f.user_version) +
                              " is newer than this build's (" +
                              std::to_string(kStoreSchemaVersion) + "); upgrade dpwsweep");
  return Status::Ok();
}

// Returns `path` as an SQLite URI "file:PATH?immutable=1" (%, ? and # escaped).
std::string ImmutableUri(const std::string& path) {
  std::string uri = "file:";
  for (const char c : path) {
    if (c == '%' || c == '?' || c == '#') {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", static_cast<unsigned char>(c));
      uri += hex;
    } else {
      uri += c;
    }
  }
  return uri + "?immutable=1";
}

// Opens `path` read-only (as an immutable snapshot with `immutable`), with a busy timeout.
StatusOr<Db> OpenReadOnly(const std::string& path, bool immutable) {
  auto opened = immutable ? Db::Open(ImmutableUri(path),
                                     SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX | SQLITE_OPEN_URI)
                          : Db::Open(path, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX);
  if (!opened.ok()) return opened.status();
  Db db = std::move(opened).value();
  if (const int rc = sqlite3_busy_timeout(db.get(), kBusyTimeoutMs); rc != SQLITE_OK)
    return db.Error(rc, "busy_timeout");
  return db;
}

// Returns the size of `file`, -1 when it does not exist.
int64_t FileSize(const std::string& file) {
  struct stat sb;
  return stat(file.c_str(), &sb) == 0 ? static_cast<int64_t>(sb.st_size) : -1;
}

// Returns the directory part of `path` ("." when none).
std::string DirOf(const std::string& path) {
  const size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// True when the first read of `path` failed with `cause` because its WAL index (-shm)
// can be neither opened nor created: the directory is not writable (a read-only file
// system) and there is no -shm.
bool CannotMakeShm(const std::string& path, const Status& cause) {
  return cause.code() == Status::Code::kIoError && FileSize(path + "-shm") < 0 &&
         access(DirOf(path).c_str(), W_OK) != 0;
}

// True when a read-only open should retry as an immutable snapshot: the -shm cannot be
// made and no WAL content would be missed.
bool NeedsImmutable(const std::string& path, const Status& cause) {
  return CannotMakeShm(path, cause) && FileSize(path + "-wal") <= 0;
}

// Returns the error of a DB whose first read failed with `cause`.
Status Unreadable(const std::string& path, const Status& cause) {
  if (!CannotMakeShm(path, cause)) return cause;
  if (FileSize(path + "-wal") > 0)
    return Status::IoError(path +
                           ": cannot read it in a directory this process cannot write: "
                           "its write-ahead log " +
                           path + "-wal has no " + path +
                           "-shm; copy the DB and its -wal to a writable directory");
  const int err = access(DirOf(path).c_str(), W_OK) == 0 ? 0 : errno;
  return Status::IoError(path + ": its directory is not writable (" + std::strerror(err) +
                         "): writing the DB needs its -wal and -shm beside it");
}

}  // namespace

const char* JobStateName(JobState s) {
  switch (s) {
    case JobState::kPending:
      return "pending";
    case JobState::kRunning:
      return "running";
    case JobState::kDone:
      return "done";
    case JobState::kFailed:
      return "failed";
  }
  return "pending";
}

struct ResultsStore::Impl {
  Db db;  // first: destroyed after every statement below
  Mode mode = Mode::kReadOnly;
  std::string path;
  bool snapshot = false;  // opened immutable
  int version = 0;        // the file's schema version

  // The sweep this process claimed (ClaimSweep), and when its heartbeat was last written.
  std::string claimed;
  std::chrono::steady_clock::time_point last_beat;
  Stmt beat;

  // The open hot-path transaction.
  bool in_txn = false;
  std::chrono::steady_clock::time_point txn_start;
  int64_t txn_statements = 0;

  // Cached statements (read-write mode).
  Stmt begin, commit, rollback;
  Stmt job_assigned, delete_curve, job_key, curve_one, curve_batch, job_done, job_retry, job_failed,
      worker_seen, worker_set_aside, save_checkpoint, drop_checkpoint;
  // Integer keys of the jobs whose curves were appended lately (id → jobs.key).
  std::unordered_map<std::string, int64_t> keys;

  // Prepare the transaction statements, and (once the schema exists) the hot path's.
  Status PrepareTransactions();
  Status PrepareHotPath();
  Status RequireWritable() const;
  Status Begin();
  Status Commit();
  void Rollback();
  // Notes that a hot-path statement ran (or failed: the transaction may be gone).
  void Counted() {
    ++txn_statements;
    if (in_txn && db.autocommit()) in_txn = false;
  }
  // Runs `body` in its own write transaction (after committing the hot-path one).
  template <typename F>
  Status InTransaction(F&& body);
  // Runs a single-row UPDATE of job `id` inside the hot-path transaction.
  Status UpdateJob(Stmt& s, const std::string& id);
  // Deletes job `id`'s rows of episodes ≥ `from`; with `from` 0 also its checkpoint.
  Status DeleteCurve(const std::string& id, int64_t from = 0);
  Status DeleteCheckpoint(const std::string& id);
  // Refreshes the claimed sweep's heartbeat in the open transaction (one of its own when
  // none is open).
  Status Beat();
  // Returns NotFound unless sweep `name` exists.
  Status RequireSweep(const std::string& name);
};

Status ResultsStore::Impl::PrepareTransactions() {
  for (auto [stmt, sql] : {std::pair<Stmt*, const char*>{&begin, "BEGIN IMMEDIATE"},
                           {&commit, "COMMIT"},
                           {&rollback, "ROLLBACK"}}) {
    auto s = db.Prepare(sql, /*persistent=*/true);
    if (!s.ok()) return s.status();
    *stmt = std::move(s).value();
  }
  return Status::Ok();
}

Status ResultsStore::Impl::PrepareHotPath() {
  struct Item {
    Stmt* stmt;
    std::string sql;
  };
  const Item items[] = {
      {&job_assigned,
       "UPDATE jobs SET state = 'running', attempts = ?2, worker = ?3, "
       "assigned_at = " STORE_SQL_NOW ", finished_at = NULL WHERE id = ?1"},
      {&delete_curve,
       "DELETE FROM curve_rows WHERE job = (SELECT key FROM jobs WHERE id = ?1) AND episode >= ?2"},
      {&save_checkpoint,
       "INSERT INTO checkpoints(job, next_episode, digest_state, record, created_at) "
       "VALUES ((SELECT key FROM jobs WHERE id = ?1), ?2, ?3, ?4, " STORE_SQL_NOW
       ") ON CONFLICT(job) DO UPDATE SET next_episode = excluded.next_episode, "
       "digest_state = excluded.digest_state, record = excluded.record, "
       "created_at = excluded.created_at"},
      {&drop_checkpoint,
       "DELETE FROM checkpoints WHERE job = (SELECT key FROM jobs WHERE id = ?1)"},
      {&job_key, "SELECT key FROM jobs WHERE id = ?1"},
      {&curve_one, CurveInsertSql(1)},
      {&curve_batch, CurveInsertSql(kCurveBatchRows)},
      {&job_done,
       "UPDATE jobs SET state = 'done', digest = ?2, cpu_seconds = ?3, "
       "finished_at = " STORE_SQL_NOW " WHERE id = ?1"},
      {&job_retry,
       "UPDATE jobs SET state = 'pending', failures = ?2, error = ?3, worker = NULL, "
       "assigned_at = NULL, finished_at = NULL WHERE id = ?1"},
      {&job_failed,
       "UPDATE jobs SET state = 'failed', failures = ?2, error = ?3, "
       "finished_at = " STORE_SQL_NOW " WHERE id = ?1"},
      {&beat, "UPDATE sweeps SET heartbeat_at = " STORE_SQL_NOW " WHERE name = ?1"},
      {&worker_seen,
       "INSERT INTO workers(id, host, pid, slots, version, jobs_done, first_seen, last_seen) "
       "VALUES (?1, ?2, ?3, ?4, ?5, ?6, " STORE_SQL_NOW ", " STORE_SQL_NOW
       ") ON CONFLICT(id) DO UPDATE SET host = excluded.host, pid = excluded.pid, "
       "slots = excluded.slots, version = excluded.version, jobs_done = excluded.jobs_done, "
       "last_seen = excluded.last_seen"},
      {&worker_set_aside, "UPDATE workers SET set_aside = ?2 WHERE id = ?1"},
  };
  for (const auto& it : items) {
    auto s = db.Prepare(it.sql, /*persistent=*/true);
    if (!s.ok()) return s.status();
    *it.stmt = std::move(s).value();
  }
  return Status::Ok();
}

Status ResultsStore::Impl::RequireWritable() const {
  if (mode != Mode::kReadWrite) return Status::InvalidArgument(path + ": opened read-only");
  return Status::Ok();
}

Status ResultsStore::Impl::Begin() {
  if (in_txn) return Status::Ok();
  STORE_RETURN_IF_ERROR(RequireWritable());
  STORE_RETURN_IF_ERROR(begin.Run());
  in_txn = true;
  txn_start = std::chrono::steady_clock::now();
  txn_statements = 0;
  return Status::Ok();
}

Status ResultsStore::Impl::Commit() {
  if (!in_txn) return Status::Ok();
  Status st = commit.Run();
  // A COMMIT that failed but left the transaction open (SQLITE_BUSY) may be retried by
  // the next Flush(); otherwise SQLite has rolled it back.
  in_txn = !st.ok() && !db.autocommit();
  return st;
}

void ResultsStore::Impl::Rollback() {
  in_txn = false;
  if (!db.autocommit()) {
    // Nothing more to do if it fails: the connection reports the error on its next use.
    (void)rollback.Run();
  }
}

template <typename F>
Status ResultsStore::Impl::InTransaction(F&& body) {
  STORE_RETURN_IF_ERROR(RequireWritable());
  STORE_RETURN_IF_ERROR(Commit());
  STORE_RETURN_IF_ERROR(Begin());
  Status st = body();
  if (st.ok()) st = Commit();
  if (!st.ok()) Rollback();
  return st;
}

Status ResultsStore::Impl::UpdateJob(Stmt& s, const std::string& id) {
  Status st = s.Run();
  Counted();
  if (!st.ok()) return st;
  if (sqlite3_changes(db.get()) != 1)
    return Status::NotFound(path + ": job " + id + ": not stored");
  return Status::Ok();
}

Status ResultsStore::Impl::DeleteCurve(const std::string& id, int64_t from) {
  STORE_RETURN_IF_ERROR(delete_curve.BindText(1, id));
  STORE_RETURN_IF_ERROR(delete_curve.BindInt(2, from));
  Status st = delete_curve.Run();
  Counted();
  if (!st.ok() || from > 0) return st;
  return DeleteCheckpoint(id);
}

Status ResultsStore::Impl::DeleteCheckpoint(const std::string& id) {
  STORE_RETURN_IF_ERROR(drop_checkpoint.BindText(1, id));
  Status st = drop_checkpoint.Run();
  Counted();
  return st;
}

Status ResultsStore::Impl::RequireSweep(const std::string& name) {
  STORE_ASSIGN_OR_RETURN(s, db.Prepare("SELECT 1 FROM sweeps WHERE name = ?1"));
  STORE_RETURN_IF_ERROR(s.BindText(1, name));
  ResetOnExit reset(s);
  STORE_ASSIGN_OR_RETURN(row, s.Step());
  if (!row) return Status::NotFound(path + ": no sweep named '" + name + "'");
  return Status::Ok();
}

Status ResultsStore::Impl::Beat() {
  last_beat = std::chrono::steady_clock::now();
  const bool own = !in_txn;
  STORE_RETURN_IF_ERROR(Begin());
  STORE_RETURN_IF_ERROR(beat.BindText(1, claimed));
  Status st = beat.Run();
  Counted();
  if (!st.ok()) return st;
  return own ? Commit() : Status::Ok();
}

// --- open ---

ResultsStore::ResultsStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

ResultsStore::~ResultsStore() {
  if (impl_ && impl_->in_txn) (void)impl_->Commit();
}

StatusOr<std::unique_ptr<ResultsStore>> ResultsStore::Open(const std::string& path, Mode mode) {
  const bool must_exist = mode == Mode::kReadWriteExisting;
  if (must_exist) mode = Mode::kReadWrite;
  const bool rw = mode == Mode::kReadWrite;
  struct stat sb;
  const bool exists = stat(path.c_str(), &sb) == 0;
  if (!exists && (errno != ENOENT || !rw || must_exist)) {
    if (errno == ENOENT)
      return Status::NotFound(must_exist ? "no such DB: " + path : path + ": no such file");
    return Status::IoError(path + ": " + std::strerror(errno));
  }
  if (must_exist && sb.st_size == 0)
    return Status::Corruption(path + " is empty: not a dpwsweep results DB");
  // Look before writing anything, through a read-only connection (which neither rolls
  // back a hot journal nor checkpoints a WAL on close): a foreign or newer file stays
  // untouched.
  auto impl = std::make_unique<Impl>();
  impl->mode = mode;
  impl->path = path;
  if (exists) {
    auto ro = OpenReadOnly(path, /*immutable=*/false);
    if (!ro.ok()) return ro.status();
    auto facts = ReadFacts(*ro);
    if (!facts.ok() && !rw && NeedsImmutable(path, facts.status())) {
      // A WAL DB on a read-only file system without its -shm (and with no WAL content to
      // miss): read the file as an immutable snapshot.
      ro = OpenReadOnly(path, /*immutable=*/true);
      if (!ro.ok()) return ro.status();
      impl->snapshot = true;
      facts = ReadFacts(*ro);
    }
    if (!facts.ok()) return Unreadable(path, facts.status());
    STORE_RETURN_IF_ERROR(CheckFacts(path, *facts));
    if (must_exist && facts->objects == 0)
      return Status::Corruption(path + " is empty: not a dpwsweep results DB");
    impl->version = static_cast<int>(facts->user_version);
    if (!rw) {
      if (facts->objects == 0) return Status::Corruption(path + ": not a dpwsweep results DB");
      if (facts->user_version < kStoreSchemaOldestReadable)
        return Status::Corruption(path + ": schema version " + std::to_string(facts->user_version) +
                                  " is older than this build's (" +
                                  std::to_string(kStoreSchemaVersion) +
                                  "); open it read-write once to upgrade it");
      impl->db = std::move(ro).value();
      return std::unique_ptr<ResultsStore>(new ResultsStore(std::move(impl)));
    }
  }
  impl->version = kStoreSchemaVersion;

  auto opened = Db::Open(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX);
  if (!opened.ok()) return opened.status();
  impl->db = std::move(opened).value();
  const Db& db = impl->db;
  if (const int rc = sqlite3_busy_timeout(db.get(), kBusyTimeoutMs); rc != SQLITE_OK)
    return db.Error(rc, "busy_timeout");
  auto journal = db.QueryText("PRAGMA journal_mode = WAL");
  if (!journal.ok()) return journal.status();
  if (*journal != "wal")
    return Status::IoError(path + ": cannot use WAL journal mode (got " + *journal + ")");
  // A 64 MiB page cache keeps the hot B-tree pages of a long sweep in memory.
  STORE_RETURN_IF_ERROR(db.Exec(
      "PRAGMA synchronous = NORMAL; PRAGMA foreign_keys = ON; PRAGMA cache_size = -65536;"));
  STORE_RETURN_IF_ERROR(impl->PrepareTransactions());

  // Create or migrate under the write lock; another writer may have done it meanwhile.
  Status st = impl->InTransaction([&]() -> Status {
    auto now = ReadFacts(db);
    if (!now.ok()) return now.status();
    STORE_RETURN_IF_ERROR(CheckFacts(path, *now));
    const int from = now->objects == 0 ? 0 : static_cast<int>(now->user_version);
    if (from == kStoreSchemaVersion) return Status::Ok();
    STORE_RETURN_IF_ERROR(store::RunMigrations(db, from, store::SchemaMigrations()));
    return db.Exec("PRAGMA application_id = " + std::to_string(kStoreApplicationId));
  });
  if (!st.ok()) return st;
  STORE_RETURN_IF_ERROR(impl->PrepareHotPath());
  return std::unique_ptr<ResultsStore>(new ResultsStore(std::move(impl)));
}

// --- sweeps and their jobs ---

Status ResultsStore::PutSweep(const SweepRecord& sweep) {
  Impl& m = *impl_;
  if (sweep.name.empty()) return Status::InvalidArgument(m.path + ": sweep name is empty");
  return m.InTransaction([&]() -> Status {
    STORE_ASSIGN_OR_RETURN(q, m.db.Prepare("SELECT spec FROM sweeps WHERE name = ?1"));
    STORE_RETURN_IF_ERROR(q.BindText(1, sweep.name));
    STORE_ASSIGN_OR_RETURN(found, q.Step());
    if (found) {
      const bool same = q.Text(0) == sweep.spec;
      q.Reset();
      if (!same)
        return Status::InvalidArgument(m.path + ": sweep '" + sweep.name +
                                       "' already exists with a different spec");
      STORE_ASSIGN_OR_RETURN(
          u,
          m.db.Prepare("UPDATE sweeps SET state = 'running', finished_at = NULL WHERE name = ?1"));
      STORE_RETURN_IF_ERROR(u.BindText(1, sweep.name));
      return u.Run();
    }
    q.Reset();
    STORE_ASSIGN_OR_RETURN(
        ins, m.db.Prepare("INSERT INTO sweeps(name, task, spec, n_jobs, state, created_at) "
                          "VALUES (?1, ?2, ?3, ?4, 'running', " STORE_SQL_NOW ")"));
    STORE_RETURN_IF_ERROR(ins.BindText(1, sweep.name));
    STORE_RETURN_IF_ERROR(ins.BindText(2, sweep.task));
    STORE_RETURN_IF_ERROR(ins.BindText(3, sweep.spec));
    STORE_RETURN_IF_ERROR(ins.BindInt(4, sweep.n_jobs));
    return ins.Run();
  });
}

namespace {

// The columns ReadSweep reads, for a file of schema `version`.
std::string SweepColumns(int version) {
  return std::string("name, task, spec, n_jobs, state, created_at, COALESCE(finished_at, ''), ") +
         (version >= 2 ? "COALESCE(coordinator_host, ''), COALESCE(coordinator_pid, 0), "
                         "(julianday('now') - julianday(heartbeat_at)) * 86400.0"
                       : "'', 0, NULL");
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
  return r;
}

}  // namespace

StatusOr<std::optional<SweepRecord>> ResultsStore::GetSweep(const std::string& name) {
  STORE_ASSIGN_OR_RETURN(s, impl_->db.Prepare("SELECT " + SweepColumns(impl_->version) +
                                              " FROM sweeps WHERE name = ?1"));
  STORE_RETURN_IF_ERROR(s.BindText(1, name));
  STORE_ASSIGN_OR_RETURN(row, s.Step());
  if (!row) return std::optional<SweepRecord>();
  return std::optional<SweepRecord>(ReadSweep(s));
}

StatusOr<std::vector<SweepRecord>> ResultsStore::ListSweeps() {
  STORE_ASSIGN_OR_RETURN(s, impl_->db.Prepare("SELECT " + SweepColumns(impl_->version) +
                                              " FROM sweeps ORDER BY created_at, rowid"));
  std::vector<SweepRecord> out;
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, s.Step());
    if (!row) break;
    out.push_back(ReadSweep(s));
  }
  return out;
}

Status ResultsStore::SetSweepState(const std::string& name, const std::string& state) {
  Impl& m = *impl_;
  if (state != "running" && !IsFinalSweepState(state))
    return Status::InvalidArgument(m.path + ": sweep state '" + state +
                                   "' is not one of running, done, failed, interrupted");
  return m.InTransaction([&]() -> Status {
    STORE_ASSIGN_OR_RETURN(
        u, m.db.Prepare("UPDATE sweeps SET state = ?2, finished_at = CASE WHEN ?2 = 'running' "
                        "THEN NULL ELSE " STORE_SQL_NOW " END WHERE name = ?1"));
    STORE_RETURN_IF_ERROR(u.BindText(1, name));
    STORE_RETURN_IF_ERROR(u.BindText(2, state));
    STORE_RETURN_IF_ERROR(u.Run());
    if (sqlite3_changes(m.db.get()) != 1)
      return Status::NotFound(m.path + ": no sweep named '" + name + "'");
    if (state != "running" && m.claimed == name) m.claimed.clear();
    return Status::Ok();
  });
}

Status ResultsStore::ClaimSweep(const std::string& name) {
  Impl& m = *impl_;
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  Status st = m.InTransaction([&]() -> Status {
    STORE_ASSIGN_OR_RETURN(
        u, m.db.Prepare("UPDATE sweeps SET state = 'running', finished_at = NULL, "
                        "coordinator_host = ?2, coordinator_pid = ?3, heartbeat_at = " STORE_SQL_NOW
                        " WHERE name = ?1"));
    STORE_RETURN_IF_ERROR(u.BindText(1, name));
    STORE_RETURN_IF_ERROR(u.BindText(2, host));
    STORE_RETURN_IF_ERROR(u.BindInt(3, static_cast<int64_t>(getpid())));
    STORE_RETURN_IF_ERROR(u.Run());
    if (sqlite3_changes(m.db.get()) != 1)
      return Status::NotFound(m.path + ": no sweep named '" + name + "'");
    return Status::Ok();
  });
  if (!st.ok()) return st;
  m.claimed = name;
  m.last_beat = std::chrono::steady_clock::now();
  return Status::Ok();
}

Status ResultsStore::AddSweepJobs(const std::string& sweep, const std::vector<NewJob>& jobs) {
  Impl& m = *impl_;
  return m.InTransaction([&]() -> Status {
    STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
    int64_t position = 0;
    {
      STORE_ASSIGN_OR_RETURN(
          q,
          m.db.Prepare("SELECT COALESCE(MAX(position) + 1, 0) FROM sweep_jobs WHERE sweep = ?1"));
      STORE_RETURN_IF_ERROR(q.BindText(1, sweep));
      STORE_ASSIGN_OR_RETURN(row, q.Step());
      if (!row) return Status::Internal(m.path + ": no next position");
      position = q.Int(0);
    }
    const auto& cols = store::ParamColumns();
    std::string sql = "INSERT INTO jobs(id, task, seed, episodes, params";
    std::string values = "VALUES (?1, ?2, ?3, ?4, ?5";
    for (size_t k = 0; k < cols.size(); ++k) {
      sql += ", " + cols[k];
      values += ", ?" + std::to_string(6 + k);
    }
    sql += ") " + values + ") ON CONFLICT(id) DO NOTHING";
    STORE_ASSIGN_OR_RETURN(ins_job, m.db.Prepare(sql));
    STORE_ASSIGN_OR_RETURN(
        ins_member, m.db.Prepare("INSERT INTO sweep_jobs(sweep, job_id, position, cell) VALUES "
                                 "(?1, ?2, ?3, ?4) ON CONFLICT(sweep, job_id) DO NOTHING"));
    for (const NewJob& nj : jobs) {
      const std::string id = JobId(nj.job);
      if (nj.id != id)
        return Status::InvalidArgument(m.path + ": job " + nj.id + ": id does not match its job (" +
                                       id + ")");
      STORE_ASSIGN_OR_RETURN(params, CanonicalJson(nj.job.params.values()));
      STORE_ASSIGN_OR_RETURN(cell, CanonicalJson(nj.cell));
      STORE_RETURN_IF_ERROR(ins_job.BindText(1, id));
      STORE_RETURN_IF_ERROR(ins_job.BindText(2, nj.job.task));
      STORE_RETURN_IF_ERROR(ins_job.BindInt(3, static_cast<int64_t>(nj.job.seed)));
      STORE_RETURN_IF_ERROR(ins_job.BindInt(4, nj.job.episodes));
      STORE_RETURN_IF_ERROR(ins_job.BindText(5, params));
      const auto& values = nj.job.params.values();
      for (size_t k = 0; k < cols.size(); ++k) {
        const int idx = static_cast<int>(6 + k);
        auto it = values.find(cols[k]);
        STORE_RETURN_IF_ERROR(it == values.end() ? ins_job.BindNull(idx)
                                                 : BindParam(ins_job, idx, it->second));
      }
      STORE_RETURN_IF_ERROR(ins_job.Run());
      STORE_RETURN_IF_ERROR(ins_member.BindText(1, sweep));
      STORE_RETURN_IF_ERROR(ins_member.BindText(2, id));
      STORE_RETURN_IF_ERROR(ins_member.BindInt(3, position));
      STORE_RETURN_IF_ERROR(ins_member.BindText(4, cell));
      STORE_RETURN_IF_ERROR(ins_member.Run());
      if (sqlite3_changes(m.db.get()) == 1) ++position;
    }
    return Status::Ok();
  });
}

StatusOr<std::vector<StoredJob>> ResultsStore::LoadSweepJobs(
    const std::string& sweep,
    const std::function<const TaskSchema*(const std::string&)>& schema_of) {
  return LoadMembers(sweep, &schema_of);
}

StatusOr<std::vector<StoredJob>> ResultsStore::LoadSweepJobStates(const std::string& sweep) {
  return LoadMembers(sweep, nullptr);
}

StatusOr<std::vector<StoredJob>> ResultsStore::LoadMembers(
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

// --- the hot path ---

Status ResultsStore::JobAssigned(const std::string& id, int64_t attempt, const std::string& worker,
                                 int64_t keep_below) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.Begin());
  STORE_RETURN_IF_ERROR(m.job_assigned.BindText(1, id));
  STORE_RETURN_IF_ERROR(m.job_assigned.BindInt(2, attempt));
  STORE_RETURN_IF_ERROR(m.job_assigned.BindText(3, worker));
  STORE_RETURN_IF_ERROR(m.UpdateJob(m.job_assigned, id));
  // Rows are only ever stored after their attempt's assignment was recorded (in the same
  // or an earlier transaction), so a first attempt has none to delete.
  return attempt > 1 ? m.DeleteCurve(id, keep_below) : Status::Ok();
}

Status ResultsStore::AppendCurve(const std::string& id, const EpisodeStats* rows, size_t n) {
  Impl& m = *impl_;
  if (n == 0) return Status::Ok();
  STORE_RETURN_IF_ERROR(m.Begin());
  auto it = m.keys.find(id);
  if (it == m.keys.end()) {
    if (m.keys.size() > 100000) m.keys.clear();  // bounded: finished jobs' keys go
    STORE_RETURN_IF_ERROR(m.job_key.BindText(1, id));
    STORE_ASSIGN_OR_RETURN(found, m.job_key.Step());
    if (!found) {
      m.job_key.Reset();
      return Status::NotFound(m.path + ": job " + id + ": not stored");
    }
    it = m.keys.emplace(id, m.job_key.Int(0)).first;
    m.job_key.Reset();
  }
  const int64_t key = it->second;
  size_t i = 0;
  for (; i + kCurveBatchRows <= n; i += kCurveBatchRows) {
    Stmt& s = m.curve_batch;
    STORE_RETURN_IF_ERROR(s.BindInt(1, key));
    for (size_t r = 0; r < kCurveBatchRows; ++r)
      STORE_RETURN_IF_ERROR(BindEpisode(s, static_cast<int>(2 + 6 * r), rows[i + r]));
    Status st = s.Run();
    m.Counted();
    if (!st.ok()) return st;
  }
  for (; i < n; ++i) {
    Stmt& s = m.curve_one;
    STORE_RETURN_IF_ERROR(s.BindInt(1, key));
    STORE_RETURN_IF_ERROR(BindEpisode(s, 2, rows[i]));
    Status st = s.Run();
    m.Counted();
    if (!st.ok()) return st;
  }
  return Status::Ok();
}

Status ResultsStore::JobDone(const std::string& id, uint64_t digest, double cpu_seconds) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.Begin());
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016" PRIx64, digest);
  STORE_RETURN_IF_ERROR(m.job_done.BindText(1, id));
  STORE_RETURN_IF_ERROR(m.job_done.BindText(2, hex));
  STORE_RETURN_IF_ERROR(m.job_done.BindDouble(3, cpu_seconds));
  STORE_RETURN_IF_ERROR(m.UpdateJob(m.job_done, id));
  return m.DeleteCheckpoint(id);  // a done job resumes from nothing
}

Status ResultsStore::JobRetry(const std::string& id, int64_t failures, const std::string& error,
                              int64_t keep_below) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.Begin());
  STORE_RETURN_IF_ERROR(m.job_retry.BindText(1, id));
  STORE_RETURN_IF_ERROR(m.job_retry.BindInt(2, failures));
  STORE_RETURN_IF_ERROR(m.job_retry.BindText(3, error));
  STORE_RETURN_IF_ERROR(m.UpdateJob(m.job_retry, id));
  return m.DeleteCurve(id, keep_below);
}

Status ResultsStore::JobFailed(const std::string& id, int64_t failures, const std::string& error,
                               int64_t keep_below) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.Begin());
  STORE_RETURN_IF_ERROR(m.job_failed.BindText(1, id));
  STORE_RETURN_IF_ERROR(m.job_failed.BindInt(2, failures));
  STORE_RETURN_IF_ERROR(m.job_failed.BindText(3, error));
  STORE_RETURN_IF_ERROR(m.UpdateJob(m.job_failed, id));
  return m.DeleteCurve(id, keep_below);  // the last attempt's rows were never verified
}

Status ResultsStore::SaveCheckpoint(const std::string& id, int64_t next_episode,
                                    uint64_t digest_state, const std::vector<uint8_t>& record) {
  Impl& m = *impl_;
  if (next_episode <= 0)
    return Status::InvalidArgument("job " + id + ": a checkpoint at episode " +
                                   std::to_string(next_episode));
  STORE_RETURN_IF_ERROR(m.Begin());
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016" PRIx64, digest_state);
  Stmt& s = m.save_checkpoint;
  STORE_RETURN_IF_ERROR(s.BindText(1, id));
  STORE_RETURN_IF_ERROR(s.BindInt(2, next_episode));
  STORE_RETURN_IF_ERROR(s.BindText(3, hex));
  STORE_RETURN_IF_ERROR(s.BindBlob(4, record.data(), record.size()));
  Status st = s.Run();
  m.Counted();
  return st;
}

Status ResultsStore::DropCheckpoint(const std::string& id) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.Begin());
  return m.DeleteCheckpoint(id);
}

StatusOr<std::optional<StoredCheckpoint>> ResultsStore::LoadCheckpoint(const std::string& id) {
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

StatusOr<int64_t> ResultsStore::CheckpointCount(const std::string& sweep) {
  Impl& m = *impl_;
  if (m.version < 3) return int64_t{0};
  STORE_ASSIGN_OR_RETURN(
      s, m.db.Prepare("SELECT COUNT(*) FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id "
                      "JOIN checkpoints AS c ON c.job = j.key WHERE sj.sweep = ?1"));
  STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
  STORE_ASSIGN_OR_RETURN(row, s.Step());
  return row ? s.Int(0) : int64_t{0};
}

Status ResultsStore::WorkerSeen(const WorkerRecord& w) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.Begin());
  Stmt& s = m.worker_seen;
  STORE_RETURN_IF_ERROR(s.BindText(1, w.id));
  STORE_RETURN_IF_ERROR(s.BindText(2, w.host));
  STORE_RETURN_IF_ERROR(s.BindInt(3, w.pid));
  STORE_RETURN_IF_ERROR(s.BindInt(4, w.slots));
  STORE_RETURN_IF_ERROR(s.BindText(5, w.version));
  STORE_RETURN_IF_ERROR(s.BindInt(6, w.jobs_done));
  Status st = s.Run();
  m.Counted();
  return st;
}

Status ResultsStore::WorkerSetAside(const std::string& id, const std::string& why) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.Begin());
  Stmt& s = m.worker_set_aside;
  STORE_RETURN_IF_ERROR(s.BindText(1, id));
  STORE_RETURN_IF_ERROR(s.BindText(2, why));
  Status st = s.Run();
  m.Counted();
  return st;
}

Status ResultsStore::Flush() {
  if (impl_->mode != Mode::kReadWrite) return Status::Ok();
  return impl_->Commit();
}

Status ResultsStore::MaybeFlush() {
  Impl& m = *impl_;
  if (!m.claimed.empty()) {
    const auto now = std::chrono::steady_clock::now();
    if (now - m.last_beat >= std::chrono::duration<double>(kCoordinatorHeartbeatS))
      STORE_RETURN_IF_ERROR(m.Beat());
  }
  if (!m.in_txn) return Status::Ok();
  if (m.txn_statements > kMaxTransactionStatements ||
      std::chrono::steady_clock::now() - m.txn_start >= kMaxTransactionAge)
    return m.Commit();
  return Status::Ok();
}

bool ResultsStore::snapshot() const { return impl_->snapshot; }

// --- queries ---

StatusOr<SweepProgress> ResultsStore::Progress(const std::string& sweep) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
  STORE_ASSIGN_OR_RETURN(
      s, m.db.Prepare(
             "SELECT COALESCE(SUM(j.state = 'pending'), 0), COALESCE(SUM(j.state = 'running'), 0), "
             "COALESCE(SUM(j.state = 'done'), 0), COALESCE(SUM(j.state = 'failed'), 0), "
             "COALESCE(SUM((SELECT count(*) FROM curve_rows AS c WHERE c.job = j.key)), 0), "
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

StatusOr<SweepActivity> ResultsStore::Activity(const std::string& sweep, double live_window_s,
                                               double rate_window_s) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
  STORE_ASSIGN_OR_RETURN(
      s, m.db.Prepare("SELECT (SELECT count(*) FROM workers WHERE last_seen >= "
                      "strftime('%Y-%m-%dT%H:%M:%fZ', 'now', ?2)), "
                      "(SELECT count(*) FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id "
                      "WHERE sj.sweep = ?1 AND j.state = 'done' AND j.finished_at >= "
                      "strftime('%Y-%m-%dT%H:%M:%fZ', 'now', ?3)), "
                      "(SELECT count(*) FROM workers WHERE last_seen >= "
                      "strftime('%Y-%m-%dT%H:%M:%fZ', 'now', ?2) AND set_aside IS NOT NULL)"));
  char live[32], rate[32];
  std::snprintf(live, sizeof live, "-%.3f seconds", live_window_s);
  std::snprintf(rate, sizeof rate, "-%.3f seconds", rate_window_s);
  STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
  STORE_RETURN_IF_ERROR(s.BindText(2, live));
  STORE_RETURN_IF_ERROR(s.BindText(3, rate));
  STORE_ASSIGN_OR_RETURN(row, s.Step());
  if (!row) return Status::Internal(m.path + ": activity: no row");
  SweepActivity a;
  a.live_workers = s.Int(0);
  a.done_recently = s.Int(1);
  a.set_aside = s.Int(2);
  a.rate_window_s = rate_window_s;
  return a;
}

StatusOr<std::vector<CellResult>> ResultsStore::CellResults(const std::string& sweep,
                                                            int64_t window) {
  Impl& m = *impl_;
  if (window < 1)
    return Status::InvalidArgument(m.path + ": window must be >= 1, got " + std::to_string(window));
  STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
  // The SELECT of the cell_final view, with the window as a parameter and the sweep
  // filtered inside (the view's outer filter would read every sweep's jobs): the same
  // expressions, so the same numbers as the view.
  const std::string sql =
      "SELECT cell, seeds_done, mean, stddev, ci95, n_test, mean_test, ci95_test FROM (" +
      store::CellFinalSelect("?2", "?1") + ") ORDER BY first_position";
  STORE_ASSIGN_OR_RETURN(s, m.db.Prepare(sql));
  STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
  STORE_RETURN_IF_ERROR(s.BindInt(2, window));
  std::vector<CellResult> out;
  const double nan = std::nan("");
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, s.Step());
    if (!row) break;
    CellResult r;
    STORE_ASSIGN_OR_RETURN(cell, ParseParamJson(s.Text(0), m.path + ": sweep " + sweep + ": cell"));
    r.cell = std::move(cell);
    r.seeds_done = s.Int(1);
    const int64_t n_test = s.Int(5);
    r.mean = s.DoubleOrNan(2);
    r.stddev = s.IsNull(3) ? (r.seeds_done == 1 ? 0.0 : nan) : s.Double(3);
    r.ci95 = s.IsNull(4) ? (r.seeds_done == 1 ? 0.0 : nan) : s.Double(4);
    r.mean_test = s.DoubleOrNan(6);
    r.ci95_test = s.IsNull(7) ? (n_test == 1 ? 0.0 : nan) : s.Double(7);
    out.push_back(std::move(r));
  }
  return out;
}

StatusOr<std::vector<CellCurve>> ResultsStore::CellCurves(const std::string& sweep, Metric metric) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
  // The cells in first-membership order.
  STORE_ASSIGN_OR_RETURN(order,
                         m.db.Prepare("SELECT cell FROM sweep_jobs WHERE sweep = ?1 GROUP BY cell "
                                      "ORDER BY MIN(position)"));
  STORE_RETURN_IF_ERROR(order.BindText(1, sweep));
  std::unordered_map<std::string, size_t> rank;
  for (;;) {
    STORE_ASSIGN_OR_RETURN(row, order.Step());
    if (!row) break;
    rank.emplace(order.Text(0), rank.size());
  }
  const bool test = metric == Metric::kTest;
  const std::string sql =
      test ? "SELECT cell, episode, lambda, n_test, mean_test, NULL, ci95_test FROM "
             "curve_stats WHERE sweep = ?1 AND n_test > 0 ORDER BY cell, episode"
           : "SELECT cell, episode, lambda, n, mean, stddev, ci95 FROM curve_stats "
             "WHERE sweep = ?1 ORDER BY cell, episode";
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
      c.lambda = s.DoubleOrNan(2);
      auto it = rank.find(cell);
      found.emplace_back(it == rank.end() ? rank.size() : it->second, std::move(c));
      last_cell = std::move(cell);
    }
    CurvePoint p;
    p.episode = s.Int(1);
    p.n = s.Int(3);
    p.mean = s.Double(4);
    p.ci95 = s.IsNull(6) ? 0.0 : s.Double(6);
    if (!test) {
      p.stddev = s.IsNull(5) ? 0.0 : s.Double(5);
    } else if (p.n > 1) {  // the view has no stddev_test: undo its ci95_test
      const double t =
          p.n - 1 <= store::kT95MaxDf ? store::StudentT95(static_cast<int>(p.n - 1)) : store::kZ975;
      p.stddev = p.ci95 * std::sqrt(static_cast<double>(p.n)) / t;
    }
    found.back().second.points.push_back(p);
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<CellCurve> out;
  out.reserve(found.size());
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

StatusOr<std::vector<JobValue>> ResultsStore::JobValues(const std::string& sweep,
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
      s, m.db.Prepare("SELECT sj.cell, j.lambda, j.seed, " + value +
                      " FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = sj.job_id "
                      "WHERE sj.sweep = ?1 AND j.state = 'done' ORDER BY sj.position"));
  STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
  STORE_RETURN_IF_ERROR(s.BindInt(2, rule.at_episode >= 0 ? rule.at_episode : rule.last));
  std::vector<JobValue> out;
  std::string last_text;
  std::map<std::string, ParamValue> last_cell;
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
    v.cell = last_cell;
    v.lambda = s.DoubleOrNan(1);
    v.seed = static_cast<uint64_t>(s.Int(2));
    v.value = s.DoubleOrNan(3);
    out.push_back(std::move(v));
  }
  return out;
}

Status ResultsStore::ExportCurves(const std::string& sweep,
                                  const std::function<Status(const ExportRow&)>& row) {
  Impl& m = *impl_;
  STORE_RETURN_IF_ERROR(m.RequireSweep(sweep));
  STORE_ASSIGN_OR_RETURN(
      s, m.db.Prepare("SELECT sj.job_id, j.seed, sj.cell, c.episode, c.train_return, "
                      "c.test_return, c.steps, c.n_states, c.n_actions FROM sweep_jobs AS sj "
                      "JOIN jobs AS j ON j.id = sj.job_id JOIN curve_rows AS c ON c.job = j.key "
                      "WHERE sj.sweep = ?1 AND j.state = 'done' ORDER BY sj.position, c.episode"));
  STORE_RETURN_IF_ERROR(s.BindText(1, sweep));
  ExportRow r;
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
