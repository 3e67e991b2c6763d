#include "coordinator/store/sqlite_handle.h"

#include <cmath>

namespace dpw::store {

Status SqliteError(int rc, const std::string& path, const std::string& what,
                   const std::string& detail) {
  switch (rc & 0xff) {
    case SQLITE_NOTADB:
    case SQLITE_CORRUPT:
      // SQLite's own words, whatever the operation: "database disk image is malformed"
      // (damaged or truncated) or "file is not a database".
      return Status::Corruption(path + ": " + sqlite3_errstr(rc & 0xff));
    default:
      break;
  }
  std::string msg = path + ": " + what + ": " + detail;
  switch (rc & 0xff) {
    case SQLITE_CONSTRAINT:
    case SQLITE_MISMATCH:
    case SQLITE_RANGE:
    case SQLITE_TOOBIG:
      return Status::InvalidArgument(std::move(msg));
    case SQLITE_IOERR:
    case SQLITE_CANTOPEN:
    case SQLITE_FULL:
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
    case SQLITE_READONLY:
    case SQLITE_PERM:
    case SQLITE_PROTOCOL:
    case SQLITE_NOLFS:
    case SQLITE_AUTH:
      return Status::IoError(std::move(msg));
    default:
      return Status::Internal(std::move(msg));
  }
}

// --- Stmt ---

Stmt::~Stmt() { sqlite3_finalize(s_); }

Stmt::Stmt(Stmt&& o) noexcept : s_(o.s_), path_(std::move(o.path_)) { o.s_ = nullptr; }

Stmt& Stmt::operator=(Stmt&& o) noexcept {
  if (this != &o) {
    sqlite3_finalize(s_);
    s_ = o.s_;
    path_ = std::move(o.path_);
    o.s_ = nullptr;
  }
  return *this;
}

Status Stmt::Check(int rc, const char* what) const {
  if (rc == SQLITE_OK) return Status::Ok();
  const char* sql = sqlite3_sql(s_);
  std::string detail = sqlite3_errmsg(sqlite3_db_handle(s_));
  if (sql) {
    std::string head(sql);
    if (head.size() > 60) head = head.substr(0, 57) + "...";
    detail += " (in: " + head + ")";
  }
  return SqliteError(rc, path_, what, detail);
}

Status Stmt::BindInt(int i, int64_t v) {
  return Check(sqlite3_bind_int64(s_, i, static_cast<sqlite3_int64>(v)), "bind");
}

Status Stmt::BindDouble(int i, double v) { return Check(sqlite3_bind_double(s_, i, v), "bind"); }

Status Stmt::BindText(int i, std::string_view v) {
  return Check(sqlite3_bind_text64(s_, i, v.data(), v.size(), SQLITE_TRANSIENT, SQLITE_UTF8),
               "bind");
}

Status Stmt::BindBlob(int i, const uint8_t* p, size_t n) {
  return Check(
      sqlite3_bind_blob64(s_, i, n ? p : reinterpret_cast<const uint8_t*>(""), n, SQLITE_TRANSIENT),
      "bind");
}

Status Stmt::BindStaticText(int i, std::string_view v) {
  return Check(sqlite3_bind_text64(s_, i, v.data(), v.size(), SQLITE_STATIC, SQLITE_UTF8), "bind");
}

Status Stmt::BindNull(int i) { return Check(sqlite3_bind_null(s_, i), "bind"); }

StatusOr<bool> Stmt::Step() {
  const int rc = sqlite3_step(s_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  Status st = Check(rc, "step");
  sqlite3_reset(s_);
  return st;
}

Status Stmt::Run() {
  ResetOnExit reset(*this);
  for (;;) {
    auto row = Step();
    if (!row.ok()) return row.status();
    if (!*row) return Status::Ok();
  }
}

void Stmt::Reset() {
  if (!s_) return;
  // The return code repeats the last step's error, which Step() already reported.
  sqlite3_reset(s_);
  sqlite3_clear_bindings(s_);
}

double Stmt::DoubleOrNan(int c) const {
  return IsNull(c) ? std::nan("") : sqlite3_column_double(s_, c);
}

std::string Stmt::Text(int c) const {
  const auto* p = sqlite3_column_text(s_, c);
  const int n = sqlite3_column_bytes(s_, c);
  return p ? std::string(reinterpret_cast<const char*>(p), static_cast<size_t>(n)) : std::string();
}

std::string_view Stmt::TextView(int c) const {
  const auto* p = sqlite3_column_text(s_, c);
  const int n = sqlite3_column_bytes(s_, c);
  return p ? std::string_view(reinterpret_cast<const char*>(p), static_cast<size_t>(n))
           : std::string_view();
}

std::vector<uint8_t> Stmt::Blob(int c) const {
  const auto* p = static_cast<const uint8_t*>(sqlite3_column_blob(s_, c));
  const int n = sqlite3_column_bytes(s_, c);
  return p ? std::vector<uint8_t>(p, p + n) : std::vector<uint8_t>();
}

// --- Db ---

Db::~Db() {
  if (db_) sqlite3_close_v2(db_);
}

Db::Db(Db&& o) noexcept : db_(o.db_), path_(std::move(o.path_)) { o.db_ = nullptr; }

Db& Db::operator=(Db&& o) noexcept {
  if (this != &o) {
    if (db_) sqlite3_close_v2(db_);
    db_ = o.db_;
    path_ = std::move(o.path_);
    o.db_ = nullptr;
  }
  return *this;
}

StatusOr<Db> Db::Open(const std::string& path, int flags) {
  Db db;
  db.path_ = path;
  const int rc = sqlite3_open_v2(path.c_str(), &db.db_, flags | SQLITE_OPEN_EXRESCODE, nullptr);
  if (rc != SQLITE_OK) {
    std::string detail = db.db_ ? sqlite3_errmsg(db.db_) : sqlite3_errstr(rc);
    return SqliteError(rc, path, "open", detail);
  }
  return db;
}

Status Db::Error(int rc, const std::string& what) const {
  return SqliteError(rc, path_, what, db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc));
}

Status Db::Exec(const std::string& sql) const {
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err);
  if (rc == SQLITE_OK) return Status::Ok();
  std::string detail = err ? err : sqlite3_errstr(rc);
  sqlite3_free(err);
  std::string head = sql.size() > 60 ? sql.substr(0, 57) + "..." : sql;
  return SqliteError(rc, path_, "exec", detail + " (in: " + head + ")");
}

StatusOr<Stmt> Db::Prepare(std::string_view sql, bool persistent) const {
  sqlite3_stmt* s = nullptr;
  const int rc = sqlite3_prepare_v3(db_, sql.data(), static_cast<int>(sql.size()),
                                    persistent ? SQLITE_PREPARE_PERSISTENT : 0, &s, nullptr);
  if (rc != SQLITE_OK) {
    sqlite3_finalize(s);
    std::string head(sql.substr(0, 60));
    return SqliteError(rc, path_, "prepare",
                       std::string(sqlite3_errmsg(db_)) + " (in: " + head + ")");
  }
  if (!s) return Status::Internal(path_ + ": prepare: empty statement");
  return Stmt(s, path_);
}

StatusOr<Stmt> Db::FirstRow(const std::string& sql) const {
  auto s = Prepare(sql);
  if (!s.ok()) return s.status();
  Stmt st = std::move(s).value();
  auto row = st.Step();
  if (!row.ok()) return row.status();
  if (!*row) return Status::Internal(path_ + ": no row from: " + sql);
  return st;
}

StatusOr<int64_t> Db::QueryInt(const std::string& sql) const {
  auto st = FirstRow(sql);
  if (!st.ok()) return st.status();
  return st->Int(0);
}

StatusOr<std::string> Db::QueryText(const std::string& sql) const {
  auto st = FirstRow(sql);
  if (!st.ok()) return st.status();
  return st->Text(0);
}

}  // namespace dpw::store
