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
#include "coordinator/store/store_impl.h"
#include "coordinator/stats/student_t.h"

namespace dpw {

using store::CurveInsertSql;
using store::Db;
using store::kBusyTimeoutMs;
using store::kCurveBatchRows;
using store::kMaxTransactionAge;
using store::kMaxTransactionStatements;
using store::ResetOnExit;
using store::Stmt;

namespace store {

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

namespace {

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

}  // namespace

StatusOr<std::string> CanonicalJson(const std::map<std::string, ParamValue>& values) {
  try {
    return ToJson(values).dump(-1, ' ', false, nlohmann::json::error_handler_t::strict);
  } catch (const std::exception& e) {
    return Status::InvalidArgument(std::string("parameter values: ") + e.what());
  }
}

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

}  // namespace store

namespace {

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

// Lets a read-only connection that has read its DB (reports, the dashboard) map the file
// instead of copying every page it scans through read(2), and keep 64 MiB of pages as
// the writer does. Only after a first read: the pragma reads the file, and on a
// read-only file system without a -shm that read must first fail the way the immutable
// fallback recognises.
Status MapForReading(const Db& db) {
  return db.Exec("PRAGMA mmap_size = 268435456; PRAGMA cache_size = -65536");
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
       "assigned_at = " STORE_SQL_NOW ", finished_at = NULL, started_at = NULL WHERE id = ?1"},
      {&job_started, "UPDATE jobs SET started_at = " STORE_SQL_NOW " WHERE id = ?1"},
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
       "assigned_at = NULL, finished_at = NULL, started_at = NULL WHERE id = ?1"},
      {&job_failed,
       "UPDATE jobs SET state = 'failed', failures = ?2, error = ?3, "
       "finished_at = " STORE_SQL_NOW " WHERE id = ?1"},
      {&beat, "UPDATE sweeps SET heartbeat_at = " STORE_SQL_NOW " WHERE name = ?1"},
      {&worker_seen,
       "INSERT INTO workers(id, host, pid, slots, version, jobs_done, first_seen, last_seen, "
       "sweep) VALUES (?1, ?2, ?3, ?4, ?5, 0, " STORE_SQL_NOW ", " STORE_SQL_NOW
       ", ?6) ON CONFLICT(id) DO UPDATE SET host = excluded.host, pid = excluded.pid, "
       "slots = excluded.slots, version = excluded.version, last_seen = excluded.last_seen, "
       "sweep = excluded.sweep"},
      {&worker_set_aside, "UPDATE workers SET set_aside = ?2 WHERE id = ?1"},
      {&worker_jobs_done,
       "UPDATE workers SET jobs_done = COALESCE(jobs_done, 0) + ?2 WHERE id = ?1"},
      {&worker_left, "UPDATE workers SET sweep = NULL WHERE id = ?1"},
      {&touch_job,
       "SELECT state, COALESCE(cpu_seconds, 0), COALESCE(worker, '') FROM jobs WHERE id = ?1"},
      {&touch_sweeps, "SELECT sweep FROM sweep_jobs WHERE job_id = ?1"},
      {&counts_add,
       "INSERT INTO sweep_counts(sweep, pending, running, done, failed, cpu_seconds, episodes) "
       "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7) ON CONFLICT(sweep) DO UPDATE SET "
       "pending = pending + excluded.pending, running = running + excluded.running, "
       "done = done + excluded.done, failed = failed + excluded.failed, "
       "cpu_seconds = cpu_seconds + excluded.cpu_seconds, episodes = episodes + excluded.episodes"},
      {&worker_done_add,
       "INSERT INTO sweep_worker_done(sweep, worker, done) VALUES (?1, ?2, ?3) "
       "ON CONFLICT(sweep, worker) DO UPDATE SET done = done + excluded.done"},
      {&record_failure,
       "INSERT INTO attempt_failures(job, attempt, worker, error, at) SELECT key, attempts, "
       "worker, ?3, " STORE_SQL_NOW " FROM jobs WHERE id = ?1 AND ?2 > failures "
       "ON CONFLICT(job, attempt) DO UPDATE SET worker = excluded.worker, "
       "error = excluded.error, at = excluded.at"},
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
  ForgetCounts();  // anything counted belonged to a transaction that is gone
  in_txn = true;
  txn_start = std::chrono::steady_clock::now();
  txn_statements = 0;
  return Status::Ok();
}

Status ResultsStore::Impl::Commit() {
  if (!in_txn) return Status::Ok();
  if (!count_deltas.empty() || !worker_done.empty()) STORE_RETURN_IF_ERROR(WriteCounts());
  Status st = commit.Run();
  // A COMMIT that failed but left the transaction open (SQLITE_BUSY) may be retried by
  // the next Flush(); otherwise SQLite has rolled it back.
  in_txn = !st.ok() && !db.autocommit();
  return st;
}

void ResultsStore::Impl::Rollback() {
  in_txn = false;
  ForgetCounts();
  if (!db.autocommit()) {
    // Nothing more to do if it fails: the connection reports the error on its next use.
    (void)rollback.Run();
  }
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
  if (!st.ok()) return st;
  STORE_RETURN_IF_ERROR(CountEpisodes(id, -static_cast<int64_t>(sqlite3_changes(db.get()))));
  if (from > 0) return st;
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
      STORE_RETURN_IF_ERROR(MapForReading(*ro));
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
    if (from != kStoreSchemaVersion) {
      STORE_RETURN_IF_ERROR(store::RunMigrations(db, from, store::SchemaMigrations()));
      STORE_RETURN_IF_ERROR(
          db.Exec("PRAGMA application_id = " + std::to_string(kStoreApplicationId)));
    }
    // Views made by a build without some task registered here lack its parameters.
    return store::RecreateStaleViews(db);
  });
  if (!st.ok()) return st;
  STORE_RETURN_IF_ERROR(impl->PrepareHotPath());
  return std::unique_ptr<ResultsStore>(new ResultsStore(std::move(impl)));
}

bool ResultsStore::snapshot() const { return impl_->snapshot; }

}  // namespace dpw
