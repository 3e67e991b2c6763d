// RAII owners of sqlite3 connections and prepared statements, with every return code
// turned into a dpw::Status naming the DB path. Internal to the results store.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/status.h"

namespace dpw::store {

// Returns the Status for SQLite result code `rc` (not SQLITE_OK/ROW/DONE): Corruption for
// NOTADB/CORRUPT, with the message "<path>: <SQLite's words>" ("database disk image is
// malformed", "file is not a database"); InvalidArgument for CONSTRAINT and bad bindings,
// IoError for I/O, open, locking, full-disk and read-only errors, Internal otherwise,
// with the message "<path>: <what>: <detail>".
Status SqliteError(int rc, const std::string& path, const std::string& what,
                   const std::string& detail);

class Db;

// A prepared statement, finalized on destruction. Move-only. The connection it was
// prepared on must outlive it.
class Stmt {
 public:
  Stmt() = default;
  ~Stmt();
  Stmt(Stmt&& o) noexcept;
  Stmt& operator=(Stmt&& o) noexcept;
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  // Binders: 1-based parameter index. Text is copied unless BindStaticText is used.
  Status BindInt(int i, int64_t v);
  Status BindDouble(int i, double v);
  Status BindText(int i, std::string_view v);
  // Binds `v` without copying: `v` must stay valid until the statement is reset.
  Status BindStaticText(int i, std::string_view v);
  Status BindNull(int i);
  // Binds a copy of the `n` bytes at `p` as a BLOB.
  Status BindBlob(int i, const uint8_t* p, size_t n);

  // Steps once: true when a row is ready, false when done.
  StatusOr<bool> Step();
  // Steps to completion (a statement that returns no rows), then resets.
  Status Run();
  // Resets the statement (ending its read) and clears its bindings.
  void Reset();

  // Column accessors for the current row (0-based).
  bool IsNull(int c) const { return sqlite3_column_type(s_, c) == SQLITE_NULL; }
  int64_t Int(int c) const { return sqlite3_column_int64(s_, c); }
  double Double(int c) const { return sqlite3_column_double(s_, c); }
  // Returns NaN for NULL, else the column as a real.
  double DoubleOrNan(int c) const;
  std::string Text(int c) const;
  // Returns the column's text without copying: valid until the next Step, Reset or
  // accessor call on column `c` (empty for NULL).
  std::string_view TextView(int c) const;
  // Returns the column's bytes (a BLOB; empty for NULL).
  std::vector<uint8_t> Blob(int c) const;

  sqlite3_stmt* get() const { return s_; }
  bool valid() const { return s_ != nullptr; }

 private:
  friend class Db;
  Stmt(sqlite3_stmt* s, std::string path) : s_(s), path_(std::move(path)) {}
  Status Check(int rc, const char* what) const;
  sqlite3_stmt* s_ = nullptr;
  std::string path_;  // of the DB, for messages
};

// Resets a statement when leaving a scope, so that no read stays open.
class ResetOnExit {
 public:
  explicit ResetOnExit(Stmt& s) : s_(s) {}
  ~ResetOnExit() { s_.Reset(); }
  ResetOnExit(const ResetOnExit&) = delete;
  ResetOnExit& operator=(const ResetOnExit&) = delete;

 private:
  Stmt& s_;
};

// A database connection, closed on destruction (statements must be gone by then).
// Move-only. Not thread-safe.
class Db {
 public:
  Db() = default;
  ~Db();
  Db(Db&& o) noexcept;
  Db& operator=(Db&& o) noexcept;
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  // Opens `path` with sqlite3_open_v2 `flags` (SQLITE_OPEN_EXRESCODE is added).
  static StatusOr<Db> Open(const std::string& path, int flags);

  // Runs `sql` (one or more statements, no rows expected).
  Status Exec(const std::string& sql) const;
  // Prepares one statement; `persistent` for long-lived cached statements.
  StatusOr<Stmt> Prepare(std::string_view sql, bool persistent = false) const;
  // Returns `sql` prepared and stepped to its first row; Internal if it has none.
  StatusOr<Stmt> FirstRow(const std::string& sql) const;
  // Returns the single integer that `sql` yields (e.g. a PRAGMA).
  StatusOr<int64_t> QueryInt(const std::string& sql) const;
  // Returns the single text value that `sql` yields.
  StatusOr<std::string> QueryText(const std::string& sql) const;

  // Returns the error for result code `rc` of operation `what`, with the connection's
  // message.
  Status Error(int rc, const std::string& what) const;

  sqlite3* get() const { return db_; }
  const std::string& path() const { return path_; }
  // Returns true iff no transaction is open.
  bool autocommit() const { return sqlite3_get_autocommit(db_) != 0; }

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

}  // namespace dpw::store
