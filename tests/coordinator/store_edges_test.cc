// The results store at its edges: the schema 1 → 2 migration, damaged files called what
// SQLite calls them, resume's refusals and the running coordinator's claim and heartbeat.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <random>
#include <thread>

#include "coordinator/store/results_writer.h"
#include "coordinator/store/schema.h"
#include "coordinator/store/sqlite_handle.h"
#include "tests/coordinator/store_test_util.h"

namespace dpw {
namespace {

using store_test::Ep;
using store_test::MakeNewJob;
using store_test::MakeSweep;
using store_test::OpenExistingOrDie;
using store_test::OpenOrDie;
using store_test::OpenReaderOrDie;
using store_test::RawDb;
using store_test::ReadBytes;
using store_test::TempDir;
using store_test::WriteBytes;
using Mode = store_test::OpenAs;
using store_test::OpenStore;

std::string ThisHost() {
  char host[256] = {};
  EXPECT_EQ(gethostname(host, sizeof host - 1), 0);
  return host;
}

// Makes a schema-1 DB at `path` the way the build of schema 1 did: this build's step 0
// alone, then the application id.
void MakeVersionOneDb(const std::string& path) {
  auto db = store::Db::Open(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  ASSERT_TRUE(db.ok()) << db.status().message();
  ASSERT_TRUE(db->Exec("PRAGMA journal_mode = WAL; BEGIN IMMEDIATE;").ok());
  const std::vector<store::MigrationStep> v1 = {store::SchemaMigrations()[0]};
  Status st = store::RunMigrations(*db, 0, v1);
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_TRUE(
      db->Exec("PRAGMA application_id = " + std::to_string(kStoreApplicationId) + "; COMMIT;")
          .ok());
}

TEST(StoreMigrationV2, VersionOneDbIsReadThenMigratedKeepingItsRows) {
  TempDir dir;
  const std::string path = dir.File("v1.db");
  MakeVersionOneDb(path);
  {
    RawDb raw(path, /*read_only=*/false);
    EXPECT_EQ(raw.One("PRAGMA user_version").num, 1);
    raw.Exec(
        "INSERT INTO sweeps(name, task, spec, n_jobs, state, created_at) VALUES ('old', "
        "'treasure_hunt', 'spec text', 0, 'running', '2026-01-01T00:00:00.000Z')");
  }
  const std::string before = ReadBytes(path);
  {
    // A read-only open reads version 1 as it is, without a coordinator recorded.
    auto ro = OpenReaderOrDie(path);
    ASSERT_NE(ro, nullptr);
    auto s = ro->GetSweep("old");
    ASSERT_TRUE(s.ok() && *s) << s.status().message();
    EXPECT_EQ((*s)->state, "running");
    EXPECT_EQ((*s)->coordinator_host, "");
    EXPECT_EQ((*s)->coordinator_pid, 0);
    EXPECT_TRUE(std::isnan((*s)->heartbeat_age_s));
  }
  EXPECT_EQ(ReadBytes(path), before);
  {
    auto rw = OpenOrDie(path);  // migrates
    ASSERT_NE(rw, nullptr);
    auto s = rw->GetSweep("old");
    ASSERT_TRUE(s.ok() && *s);
    EXPECT_EQ((*s)->spec, "spec text");
    EXPECT_TRUE(std::isnan((*s)->heartbeat_age_s));
    ASSERT_TRUE(rw->ClaimSweep("old").ok());
  }
  RawDb raw(path);
  EXPECT_EQ(raw.One("PRAGMA user_version").num, kStoreSchemaVersion);
  EXPECT_EQ(raw.One("PRAGMA integrity_check").text, "ok");
  EXPECT_EQ(raw.One("SELECT coordinator_host FROM sweeps WHERE name = 'old'").text, ThisHost());
  EXPECT_EQ(raw.One("SELECT coordinator_pid FROM sweeps WHERE name = 'old'").num,
            static_cast<double>(getpid()));
  EXPECT_EQ(raw.One("SELECT count(*) FROM t95").num, 1000);
}

// ---------------------------------------------------------------- damaged files

// A results DB of a few jobs with curves, checkpointed and closed.
void MakeResultsDb(const std::string& path) {
  auto s = OpenOrDie(path);
  ASSERT_NE(s, nullptr);
  ASSERT_TRUE(s->PutSweep(MakeSweep("a", 40)).ok());
  std::vector<NewJob> jobs;
  for (int seed = 0; seed < 40; ++seed) jobs.push_back(MakeNewJob({{"lambda", 0.5}}, seed, 300));
  ASSERT_TRUE(s->AddSweepJobs("a", jobs).ok());
  for (const auto& j : jobs) {
    ASSERT_TRUE(s->JobAssigned(j.id, 1, "w").ok());
    std::vector<EpisodeStats> rows;
    for (int e = 0; e < 300; ++e) rows.push_back(Ep(e, 0.25 * e + j.job.seed));
    ASSERT_TRUE(s->AppendCurve(j.id, rows.data(), rows.size()).ok());
    ASSERT_TRUE(s->JobDone(j.id, 1, 0.1).ok());
  }
  ASSERT_TRUE(s->Flush().ok());
}

// True when `msg` is "<path>: " followed by SQLite's words for a damaged file.
bool IsMalformed(const std::string& path, const std::string& msg) {
  return msg == path + ": database disk image is malformed" ||
         msg == path + ": file is not a database";
}

// Returns the first error of opening `path` in `mode` and reading everything in it.
Status OpenAndReadAll(const std::string& path, Mode mode) {
  auto s = OpenStore(path, mode);
  if (!s.ok()) return s.status();
  auto p = (*s)->Progress("a");
  if (!p.ok()) return p.status();
  return (*s)->ExportCurves("a", [](const ExportRow&) { return Status::Ok(); });
}

TEST(StoreMalformed, TruncatedDbIsMalformedAtEverySizeAndUntouched) {
  TempDir dir;
  const std::string good = dir.File("good.db");
  MakeResultsDb(good);
  ASSERT_FALSE(std::filesystem::exists(good + "-wal"));
  const std::string bytes = ReadBytes(good);
  const size_t page = 4096;
  ASSERT_GT(bytes.size(), 20 * page);
  const size_t half = bytes.size() / 2 / page * page;
  for (const size_t size :
       {size_t{50}, size_t{100}, page, 2 * page, half, half + 1000, bytes.size() - page}) {
    const std::string path = dir.File("cut" + std::to_string(size) + ".db");
    WriteBytes(path, bytes.substr(0, size));
    for (const Mode mode : {Mode::kReader, Mode::kWriter, Mode::kExistingWriter}) {
      const Status st = OpenAndReadAll(path, mode);
      EXPECT_EQ(st.code(), Status::Code::kCorruption) << size << ": " << st.message();
      EXPECT_TRUE(IsMalformed(path, st.message())) << size << ": " << st.message();
      EXPECT_EQ(ReadBytes(path), bytes.substr(0, size)) << size << ": file changed";
    }
  }
}

TEST(StoreMalformed, GarbagePagesAreMalformedWhereRead) {
  TempDir dir;
  const std::string path = dir.File("garbage.db");
  MakeResultsDb(path);
  std::string bytes = ReadBytes(path);
  const size_t page = 4096, pages = bytes.size() / page;
  std::mt19937_64 rng(7);
  for (size_t p = pages / 4; p < 3 * pages / 4; ++p)
    for (size_t i = 0; i < page; ++i) bytes[p * page + i] = static_cast<char>(rng() & 0xff);
  WriteBytes(path, bytes);
  const Status st = OpenAndReadAll(path, Mode::kReader);
  EXPECT_EQ(st.code(), Status::Code::kCorruption) << st.message();
  EXPECT_EQ(st.message(), path + ": database disk image is malformed");
}

TEST(StoreMalformed, ForeignSqliteDbIsStillNotADpwsweepDb) {
  TempDir dir;
  const std::string path = dir.File("other.db");
  {
    RawDb raw(path, /*read_only=*/false);
    raw.Exec("CREATE TABLE foo(x); INSERT INTO foo VALUES (1);");
  }
  for (const Mode mode : {Mode::kReader, Mode::kWriter, Mode::kExistingWriter})
    EXPECT_EQ(OpenStore(path, mode).status().message(), path + ": not a dpwsweep results DB");
}

// ---------------------------------------------------------------- resume's open

TEST(StoreResumeOpen, MissingAndEmptyFilesAreRefusedUntouched) {
  TempDir dir;
  const std::string missing = dir.File("missing.db");
  auto s = ResultsWriter::OpenExisting(missing);
  EXPECT_EQ(s.status().code(), Status::Code::kNotFound);
  EXPECT_EQ(s.status().message(), "no such DB: " + missing);
  EXPECT_FALSE(std::filesystem::exists(missing));

  const std::string empty = dir.File("empty.db");
  WriteBytes(empty, "");
  struct stat before;
  ASSERT_EQ(stat(empty.c_str(), &before), 0);
  s = ResultsWriter::OpenExisting(empty);
  EXPECT_EQ(s.status().code(), Status::Code::kCorruption);
  EXPECT_EQ(s.status().message(), empty + " is empty: not a dpwsweep results DB");
  struct stat after;
  ASSERT_EQ(stat(empty.c_str(), &after), 0);
  EXPECT_EQ(after.st_size, 0);
  EXPECT_EQ(after.st_mtim.tv_sec, before.st_mtim.tv_sec);
  EXPECT_EQ(after.st_mtim.tv_nsec, before.st_mtim.tv_nsec);
  EXPECT_FALSE(std::filesystem::exists(empty + "-wal"));

  // An SQLite file without any schema is as empty.
  const std::string blank = dir.File("blank.db");
  {
    RawDb raw(blank, /*read_only=*/false);
    raw.Exec("PRAGMA user_version = 0; VACUUM;");
  }
  const std::string blank_bytes = ReadBytes(blank);
  EXPECT_EQ(ResultsWriter::OpenExisting(blank).status().message(),
            blank + " is empty: not a dpwsweep results DB");
  EXPECT_EQ(ReadBytes(blank), blank_bytes);

  // A results DB opens as with Open(); a missing path still makes one with Open().
  const std::string made = dir.File("made.db");
  { ASSERT_NE(OpenOrDie(made), nullptr); }
  EXPECT_NE(OpenExistingOrDie(made), nullptr);
}

// ---------------------------------------------------------------- the coordinator's claim

std::string HeartbeatAt(const std::string& path) {
  RawDb raw(path);
  return raw.One("SELECT heartbeat_at FROM sweeps WHERE name = 'a'").text;
}

TEST(StoreClaim, RecordsHostPidAndAHeartbeatThatMaybeFlushRefreshesUntilFinal) {
  TempDir dir;
  const std::string path = dir.File("r.db");
  auto s = OpenOrDie(path);
  ASSERT_NE(s, nullptr);
  ASSERT_TRUE(s->PutSweep(MakeSweep("a", 0)).ok());
  ASSERT_TRUE(s->SetSweepState("a", "interrupted").ok());
  EXPECT_EQ(s->ClaimSweep("nope").code(), Status::Code::kNotFound);
  ASSERT_TRUE(s->ClaimSweep("a").ok());
  {
    auto ro = OpenReaderOrDie(path);
    auto rec = ro->GetSweep("a");
    ASSERT_TRUE(rec.ok() && *rec);
    EXPECT_EQ((*rec)->state, "running");
    EXPECT_EQ((*rec)->finished_at, "");
    EXPECT_EQ((*rec)->coordinator_host, ThisHost());
    EXPECT_EQ((*rec)->coordinator_pid, static_cast<int64_t>(getpid()));
    EXPECT_GE((*rec)->heartbeat_age_s, -1.0);
    EXPECT_LT((*rec)->heartbeat_age_s, 5.0);
  }
  // An idle coordinator calls MaybeFlush() often; the heartbeat moves about every 2 s.
  const std::string first = HeartbeatAt(path);
  const auto t0 = std::chrono::steady_clock::now();
  std::string now = first;
  while (now == first && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)) {
    ASSERT_TRUE(s->MaybeFlush().ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    now = HeartbeatAt(path);
  }
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(now, first) << "no heartbeat within 10 s";
  EXPECT_GE(took, kCoordinatorHeartbeatS - 0.2);
  // A final state ends the claim: no more heartbeats.
  ASSERT_TRUE(s->SetSweepState("a", "done").ok());
  const std::string last = HeartbeatAt(path);
  const auto t1 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t1 <
         std::chrono::duration<double>(kCoordinatorHeartbeatS + 0.5)) {
    ASSERT_TRUE(s->MaybeFlush().ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(HeartbeatAt(path), last);
}

}  // namespace
}  // namespace dpw
