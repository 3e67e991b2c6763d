// Helpers of the results store tests: temporary directories, jobs, curves and a raw
// sqlite3 connection for checking what a user would see from the sqlite3 shell.
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/job_id.h"
#include "coordinator/store/results_reader.h"
#include "coordinator/store/results_writer.h"
#include "coordinator/store/schema.h"
#include "coordinator/store/sqlite_handle.h"
#include "envs/task_registry.h"

namespace dpw::store_test {

// A fresh directory, removed with its contents on destruction.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "dpw_store_XXXXXX").string();
    if (!mkdtemp(tmpl.data())) ADD_FAILURE() << "mkdtemp failed";
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

inline const TaskSchema* Schema(const std::string& name) { return FindTask(name); }

// Returns the job of treasure_hunt with `cell` and `fixed` values as a sweep member.
inline NewJob MakeNewJob(const std::map<std::string, ParamValue>& cell, int64_t seed,
                         int64_t episodes, const std::map<std::string, ParamValue>& fixed = {}) {
  std::map<std::string, ParamValue> given = fixed;
  for (const auto& [k, v] : cell) given[k] = v;
  auto job = MakeJob(*FindTask("treasure_hunt"), given, seed, episodes);
  EXPECT_TRUE(job.ok()) << job.status().message();
  NewJob nj;
  nj.job = job.value();
  nj.id = JobId(nj.job);
  nj.cell = cell;
  return nj;
}

inline SweepRecord MakeSweep(const std::string& name, int64_t n_jobs,
                             const std::string& spec = "spec text") {
  SweepRecord s;
  s.name = name;
  s.task = "treasure_hunt";
  s.spec = spec;
  s.n_jobs = n_jobs;
  return s;
}

inline EpisodeStats Ep(int64_t episode, double train, double test = NAN, int64_t n_states = 1) {
  EpisodeStats e;
  e.episode = episode;
  e.train_return = train;
  e.test_return = test;
  e.steps = 10 + episode;
  e.n_states = n_states;
  e.n_actions = 2 * n_states;
  return e;
}

// How a test opens a DB: read-only (ResultsReader::Open), for writing (ResultsWriter::
// Open) or for writing a DB that must exist (ResultsWriter::OpenExisting).
enum class OpenAs { kReader, kWriter, kExistingWriter };

// Opens `path` as `as`.
inline StatusOr<std::unique_ptr<ResultsReader>> OpenStore(const std::string& path, OpenAs as) {
  if (as == OpenAs::kReader) return ResultsReader::Open(path);
  auto w = as == OpenAs::kWriter ? ResultsWriter::Open(path) : ResultsWriter::OpenExisting(path);
  if (!w.ok()) return w.status();
  return std::unique_ptr<ResultsReader>(std::move(w).value());
}

// Returns `s`'s store, or nullptr after a failed expectation naming its error.
template <typename T>
std::unique_ptr<T> OrDie(StatusOr<std::unique_ptr<T>> s) {
  EXPECT_TRUE(s.ok()) << s.status().message();
  if (!s.ok()) return nullptr;
  return std::move(s).value();
}

// Opens `path` for writing (creating it), or nullptr after a failed expectation.
inline std::unique_ptr<ResultsWriter> OpenOrDie(const std::string& path) {
  return OrDie(ResultsWriter::Open(path));
}
// Opens `path` read-only, or nullptr after a failed expectation.
inline std::unique_ptr<ResultsReader> OpenReaderOrDie(const std::string& path) {
  return OrDie(ResultsReader::Open(path));
}
// Opens `path`, which must be a results DB, for writing, or nullptr likewise.
inline std::unique_ptr<ResultsWriter> OpenExistingOrDie(const std::string& path) {
  return OrDie(ResultsWriter::OpenExisting(path));
}

// Creates a dpwsweep DB at `path` as a build of schema `version` left it (the first
// `version` migration steps, WAL, our application id); returns whether that worked (a
// failure is a test failure).
inline bool MakeDbOfVersion(const std::string& path, int version) {
  auto db = store::Db::Open(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  EXPECT_TRUE(db.ok()) << db.status().message();
  if (!db.ok()) return false;
  const auto& all = store::SchemaMigrations();
  const std::vector<store::MigrationStep> steps(all.begin(), all.begin() + version);
  Status st = db->Exec("PRAGMA journal_mode = WAL; BEGIN IMMEDIATE;");
  if (st.ok()) st = store::RunMigrations(*db, 0, steps);
  if (st.ok())
    st = db->Exec("PRAGMA application_id = " + std::to_string(kStoreApplicationId) + "; COMMIT;");
  EXPECT_TRUE(st.ok()) << st.message();
  return st.ok();
}

// One result row of a raw query: NULL, or a number and its text.
struct Cell {
  bool null = true;
  double num = 0.0;
  std::string text;
};
using Rows = std::vector<std::vector<Cell>>;

// A plain sqlite3 connection, as a user's shell would have (no custom functions).
class RawDb {
 public:
  explicit RawDb(const std::string& path, bool read_only = true) {
    const int rc = sqlite3_open_v2(
        path.c_str(), &db_,
        read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
    EXPECT_EQ(rc, SQLITE_OK) << path;
    sqlite3_busy_timeout(db_, 5000);
  }
  ~RawDb() { sqlite3_close_v2(db_); }
  RawDb(const RawDb&) = delete;
  RawDb& operator=(const RawDb&) = delete;

  // Runs `sql` and returns its rows; a failure is a test failure.
  Rows Query(const std::string& sql) {
    Rows rows;
    sqlite3_stmt* s = nullptr;
    int rc = sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr);
    EXPECT_EQ(rc, SQLITE_OK) << sqlite3_errmsg(db_) << " in " << sql;
    if (rc != SQLITE_OK) return rows;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
      std::vector<Cell> row;
      for (int c = 0; c < sqlite3_column_count(s); ++c) {
        Cell cell;
        cell.null = sqlite3_column_type(s, c) == SQLITE_NULL;
        cell.num = sqlite3_column_double(s, c);
        const auto* t = sqlite3_column_text(s, c);
        if (t) cell.text = reinterpret_cast<const char*>(t);
        row.push_back(cell);
      }
      rows.push_back(row);
    }
    EXPECT_EQ(rc, SQLITE_DONE) << sqlite3_errmsg(db_) << " in " << sql;
    sqlite3_finalize(s);
    return rows;
  }
  // Returns the one value of `sql`.
  Cell One(const std::string& sql) {
    Rows r = Query(sql);
    EXPECT_EQ(r.size(), 1u) << sql;
    if (r.empty() || r[0].empty()) return {};
    return r[0][0];
  }
  sqlite3* get() const { return db_; }
  void Exec(const std::string& sql) {
    char* err = nullptr;
    EXPECT_EQ(sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK)
        << (err ? err : "") << " in " << sql;
    sqlite3_free(err);
  }
  // Runs `sql`; returns whether it succeeded (a failure is expected by the caller).
  bool TryExec(const std::string& sql) {
    return sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr) == SQLITE_OK;
  }

 private:
  sqlite3* db_ = nullptr;
};

// Every row of `sql` on `db` as one text, a line per row and "|" after each value
// (NULL as "NULL"): for comparing what a query sees.
inline std::string Dump(RawDb& db, const std::string& sql) {
  std::string out;
  for (const auto& row : db.Query(sql)) {
    for (const auto& c : row) out += (c.null ? "NULL" : c.text) + "|";
    out += "\n";
  }
  return out;
}

}  // namespace dpw::store_test
