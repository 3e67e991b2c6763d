// The results DB at its edges, through the real commands: read-only use (a read-only
// file system, a read-only file), resume's refusals, damaged files, and `status` of a
// sweep whose coordinator is gone (SIGKILL, a full disk).
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "tests/integration/sweep_fixture.h"

namespace dpw::testing {
namespace {

using std::chrono::seconds;

std::string Spec(const std::string& name, int seeds, int episodes) {
  return "name = \"" + name + "\"\ntask = \"treasure_hunt\"\nseeds = " + std::to_string(seeds) +
         "\nepisodes = " + std::to_string(episodes) + "\n[grid]\nlambda = [0.0, 0.5]\n";
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// A tmpfs mounted at a folder for the test's lifetime (root only); detached on exit.
class Tmpfs {
 public:
  Tmpfs(const std::string& dir, const std::string& size) : dir_(dir) {
    std::filesystem::create_directories(dir);
    const std::string opts = "size=" + size;
    if (mount("tmpfs", dir.c_str(), "tmpfs", 0, opts.c_str()) == 0)
      mounted_ = true;
    else
      error_ = std::strerror(errno);
  }
  ~Tmpfs() {
    if (mounted_) umount2(dir_.c_str(), MNT_DETACH);
  }
  Tmpfs(const Tmpfs&) = delete;
  Tmpfs& operator=(const Tmpfs&) = delete;
  bool mounted() const { return mounted_; }
  const std::string& error() const { return error_; }
  // Remounts it read-only (`ro`) or read-write; returns whether that worked.
  bool Remount(bool ro) {
    return mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT | (ro ? MS_RDONLY : 0), nullptr) == 0;
  }

 private:
  std::string dir_;
  bool mounted_ = false;
  std::string error_;
};

class DbEdgesTest : public SweepFixture {
 protected:
  // Mounts a tmpfs of `size` at dir_/mnt and moves db_ there; nullptr (and why in
  // `why`) when this process may not mount (not root, no CAP_SYS_ADMIN).
  std::unique_ptr<Tmpfs> MountDbDir(const std::string& size, std::string* why) {
    if (geteuid() != 0) {
      *why = "needs root to mount a tmpfs";
      return nullptr;
    }
    auto fs = std::make_unique<Tmpfs>(dir_ + "/mnt", size);
    if (!fs->mounted()) {
      *why = "mounting a tmpfs failed: " + fs->error();
      return nullptr;
    }
    db_ = dir_ + "/mnt/results.db";
    return fs;
  }

  // The outputs of the read-only commands on the sweep `name`; expects each to succeed.
  struct ReadOuts {
    std::string status, results, export_csv, export_json, compare;
  };
  ReadOuts ReadAll(const std::string& name, const std::string& plot_out) {
    ReadOuts o;
    auto st = RunCoordinator({"status", "--sweep", name});
    EXPECT_EQ(st.exit_code, 0) << st.err;
    o.status = st.out;
    auto r = RunCoordinator({"results", "--sweep", name, "--format", "csv"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    o.results = r.out;
    auto e = RunCoordinator({"export", "--sweep", name});
    EXPECT_EQ(e.exit_code, 0) << e.err;
    o.export_csv = e.out;
    auto j = RunCoordinator({"export", "--sweep", name, "--format", "json"});
    EXPECT_EQ(j.exit_code, 0) << j.err;
    o.export_json = j.out;
    auto c = RunCoordinator({"compare", "--sweep", name, "--format", "csv"});
    EXPECT_EQ(c.exit_code, 0) << c.err;
    o.compare = c.out;
    auto p = RunCoordinator({"plot", "--sweep", name, "--out", plot_out});
    EXPECT_EQ(p.exit_code, 0) << p.err;
    EXPECT_GT(std::filesystem::file_size(plot_out), 1000u);
    return o;
  }
};

TEST_F(DbEdgesTest, ResumeRefusesMissingAndEmptyDbsWithoutWritingAnything) {
  auto r = RunCoordinator({"resume", "--local-workers", "1"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, "error: no such DB: " + db_ + "\n");
  EXPECT_FALSE(std::filesystem::exists(db_));

  std::ofstream(db_).close();
  struct stat before;
  ASSERT_EQ(stat(db_.c_str(), &before), 0);
  r = RunCoordinator({"resume", "--local-workers", "1"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, "error: " + db_ + " is empty: not a dpwsweep results DB\n");
  struct stat after;
  ASSERT_EQ(stat(db_.c_str(), &after), 0);
  EXPECT_EQ(after.st_size, 0);
  EXPECT_EQ(after.st_mtim.tv_sec, before.st_mtim.tv_sec);
  EXPECT_EQ(after.st_mtim.tv_nsec, before.st_mtim.tv_nsec);
  EXPECT_FALSE(std::filesystem::exists(db_ + "-wal"));
  EXPECT_FALSE(std::filesystem::exists(db_ + "-shm"));
}

TEST_F(DbEdgesTest, DamagedDbIsCalledMalformedByEveryCommand) {
  const std::string spec = WriteSpec(Spec("cut", 6, 400));
  auto r = RunCoordinator({"sweep", spec, "--local-workers", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string bytes = Slurp(db_);
  ASSERT_GT(bytes.size(), 8 * 4096u);
  ASSERT_FALSE(std::filesystem::exists(db_ + "-wal"));
  std::filesystem::resize_file(db_, bytes.size() / 2 / 4096 * 4096);
  const std::string cut = Slurp(db_);
  const std::string want = "error: " + db_ + ": database disk image is malformed\n";
  for (const std::vector<std::string>& cmd : {std::vector<std::string>{"status"},
                                              {"results"},
                                              {"export", "--sweep", "cut"},
                                              {"plot", "--sweep", "cut", "--out", dir_ + "/f.png"},
                                              {"compare", "--sweep", "cut"},
                                              {"resume", "--local-workers", "1"},
                                              {"sweep", spec, "--local-workers", "1"}}) {
    auto c = RunCoordinator(cmd);
    EXPECT_NE(c.exit_code, 0) << cmd[0];
    EXPECT_EQ(c.err, want) << cmd[0];
    EXPECT_EQ(Slurp(db_), cut) << cmd[0] << " changed the file";
  }
}

TEST_F(DbEdgesTest, ReadOnlyFileInAWritableFolderIsReadUnchanged) {
  const std::string spec = WriteSpec(Spec("ro-file", 4, 50));
  auto r = RunCoordinator({"sweep", spec, "--local-workers", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const ReadOuts want = ReadAll("ro-file", dir_ + "/a.png");
  ASSERT_EQ(chmod(db_.c_str(), 0444), 0);
  const std::string bytes = Slurp(db_);
  const ReadOuts got = ReadAll("ro-file", dir_ + "/b.png");
  EXPECT_EQ(got.results, want.results);
  EXPECT_EQ(got.export_csv, want.export_csv);
  EXPECT_EQ(got.export_json, want.export_json);
  EXPECT_EQ(got.compare, want.compare);
  EXPECT_TRUE(Contains(got.status, "sweep ro-file (treasure_hunt): done")) << got.status;
  EXPECT_EQ(Slurp(db_), bytes);
}

TEST_F(DbEdgesTest, ReadOnlyCommandsWorkOnAReadOnlyFileSystem) {
  std::string why;
  auto fs = MountDbDir("16m", &why);
  if (!fs) GTEST_SKIP() << why;
  const std::string spec = WriteSpec(Spec("rofs", 4, 60));
  auto r = RunCoordinator({"sweep", spec, "--local-workers", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const ReadOuts want = ReadAll("rofs", dir_ + "/a.png");
  // The readers left an empty WAL and its index; a DB copied onto read-only media comes
  // without them.
  ASSERT_EQ(std::filesystem::file_size(db_ + "-wal"), 0u);
  std::filesystem::remove(db_ + "-wal");
  std::filesystem::remove(db_ + "-shm");
  ASSERT_TRUE(fs->Remount(/*ro=*/true)) << std::strerror(errno);
  ASSERT_NE(access(db_.c_str(), W_OK), 0);  // really read-only now
  const ReadOuts got = ReadAll("rofs", dir_ + "/b.png");
  EXPECT_EQ(got.results, want.results);
  EXPECT_EQ(got.export_csv, want.export_csv);
  EXPECT_EQ(got.export_json, want.export_json);
  EXPECT_EQ(got.compare, want.compare);
  EXPECT_TRUE(Contains(got.status, "sweep rofs (treasure_hunt): done")) << got.status;
  EXPECT_TRUE(Contains(got.status, "immutable snapshot")) << got.status;
  // Writing commands fail with the reason, and nothing is written.
  auto w = RunCoordinator({"resume", "--local-workers", "1"});
  EXPECT_NE(w.exit_code, 0);
  EXPECT_TRUE(Contains(w.err, db_ + ": its directory is not writable (Read-only file system)"))
      << w.err;

  // A WAL with content but no -shm cannot be read without losing that content: refused.
  ASSERT_TRUE(fs->Remount(/*ro=*/false));
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open_v2(db_.c_str(), &raw, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK);
    int off = -1;
    sqlite3_db_config(raw, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, &off);
    ASSERT_EQ(sqlite3_exec(raw,
                           "PRAGMA wal_autocheckpoint = 0; INSERT INTO workers(id) VALUES "
                           "('wal-only')",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close_v2(raw);
  }
  ASSERT_GT(std::filesystem::file_size(db_ + "-wal"), 0u);
  // With its -shm the WAL is read on the read-only file system.
  ASSERT_TRUE(fs->Remount(/*ro=*/true));
  auto st = RunCoordinator({"status"});
  EXPECT_EQ(st.exit_code, 0) << st.err;
  EXPECT_FALSE(Contains(st.out, "immutable snapshot")) << st.out;
  ASSERT_TRUE(fs->Remount(/*ro=*/false));
  std::filesystem::remove(db_ + "-shm");
  ASSERT_TRUE(fs->Remount(/*ro=*/true));
  st = RunCoordinator({"status"});
  EXPECT_NE(st.exit_code, 0);
  EXPECT_TRUE(Contains(st.err, "its write-ahead log " + db_ + "-wal has no " + db_ + "-shm"))
      << st.err;
}

TEST_F(DbEdgesTest, KilledCoordinatorIsShownNotRunningWithoutAnEta) {
  const std::string spec = WriteSpec(Spec("killed", 16, 3000));
  auto c = Coordinator({"sweep", spec, "--local-workers", "2"});
  ASSERT_TRUE(c->WaitForStderr("jobs done: 3", seconds(60))) << "sweep did not progress";
  auto live = RunCoordinator({"status"});
  EXPECT_EQ(live.exit_code, 0) << live.err;
  EXPECT_TRUE(Contains(live.out, "sweep killed (treasure_hunt): running\n")) << live.out;
  EXPECT_TRUE(Contains(live.out, "ETA: ")) << live.out;
  c->Signal(SIGKILL);
  EXPECT_EQ(c->Wait(seconds(10)).exit_code, 128 + SIGKILL);
  auto gone = RunCoordinator({"status"});
  EXPECT_EQ(gone.exit_code, 0) << gone.err;
  EXPECT_TRUE(
      Contains(gone.out, "sweep killed (treasure_hunt): not running (coordinator last seen "))
      << gone.out;
  EXPECT_TRUE(Contains(gone.out, " ago)\n")) << gone.out;
  EXPECT_FALSE(Contains(gone.out, "ETA")) << gone.out;
  EXPECT_FALSE(Contains(gone.out, "throughput")) << gone.out;
  // resume takes it over: running again, then done.
  auto r = RunCoordinator({"resume", "--local-workers", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto done = RunCoordinator({"status"});
  EXPECT_TRUE(Contains(done.out, "sweep killed (treasure_hunt): done\n")) << done.out;
  ExpectCompleteAndIdentical(spec);
}

TEST_F(DbEdgesTest, FullDiskExitIsShownNotRunningAndResumeFinishesElsewhere) {
  std::string why;
  auto fs = MountDbDir("512k", &why);
  if (!fs) GTEST_SKIP() << why;
  // 48 000 curve rows: over 1 MiB.
  const std::string spec = WriteSpec(Spec("full", 24, 1000));
  auto r = RunCoordinator({"sweep", spec, "--local-workers", "2"});
  ASSERT_NE(r.exit_code, 0) << "the sweep fit into 512 KiB";
  EXPECT_TRUE(Contains(r.err, "database or disk is full")) << r.err;
  auto st = RunCoordinator({"status"});
  EXPECT_EQ(st.exit_code, 0) << st.err;
  EXPECT_TRUE(Contains(st.out, "sweep full (treasure_hunt): not running (coordinator last seen "))
      << st.out;
  EXPECT_FALSE(Contains(st.out, "ETA")) << st.out;
  // Nothing committed was lost: moved to a roomy folder, resume completes it.
  const std::string mnt_db = db_;
  db_ = dir_ + "/moved.db";
  for (const char* ext : {"", "-wal", "-shm"})
    if (std::filesystem::exists(mnt_db + ext)) std::filesystem::copy_file(mnt_db + ext, db_ + ext);
  auto resumed = RunCoordinator({"resume", "--local-workers", "2"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  ExpectCompleteAndIdentical(spec);
}

}  // namespace
}  // namespace dpw::testing

namespace dpw::testing {
namespace {

// A new sweep is recorded while it runs: interrupted before every job is recorded, it
// holds a prefix of its jobs, `status` still counts them all (the rest pending), and
// `resume` records the rest, in order, before it finishes.
TEST_F(DbEdgesTest, ASweepInterruptedWhileItIsRecordedCountsEveryJobAndResumeRecordsTheRest) {
  const int64_t n = 60000;  // 2 cells × 30 000 seeds: seconds of recording, not milliseconds
  const std::string spec = WriteSpec(Spec("rec", 30000, 1));
  auto c = Coordinator({"sweep", spec, "--local-workers", "0"});
  ASSERT_TRUE(c->WaitForStderr("recording 60000 job(s) while it runs", seconds(60)))
      << c->output().err;
  c->Signal(SIGINT);
  EXPECT_EQ(c->Wait(seconds(60)).exit_code, 130);
  const int64_t members = QueryInt(db_, "SELECT count(*) FROM sweep_jobs WHERE sweep = 'rec'");
  EXPECT_GE(members, 2000);  // the first batch, before any assignment
  EXPECT_LT(members, n) << "the interrupt came after every job was recorded";
  auto st = RunCoordinator({"status", "--sweep", "rec"});
  EXPECT_EQ(st.exit_code, 0) << st.err;
  EXPECT_TRUE(Contains(st.out,
                       "jobs: 60000 total, 0 done, 0 running, 0 queued on workers, "
                       "60000 pending, 0 failed"))
      << st.out;
  auto list = RunCoordinator({"list"});
  EXPECT_TRUE(Contains(list.out, "60000")) << list.out;
  // resume records the rest (no workers: it is stopped once everything is recorded).
  auto r = Coordinator({"resume", "--sweep", "rec", "--local-workers", "0"});
  ASSERT_TRUE(r->WaitForStderr("every job recorded", seconds(120))) << r->output().err;
  r->Signal(SIGINT);
  EXPECT_EQ(r->Wait(seconds(60)).exit_code, 130);
  EXPECT_EQ(QueryInt(db_, "SELECT count(*) FROM sweep_jobs WHERE sweep = 'rec'"), n);
  EXPECT_EQ(QueryInt(db_, "SELECT count(DISTINCT position) FROM sweep_jobs WHERE sweep = 'rec'"),
            n);
  EXPECT_EQ(QueryInt(db_, "SELECT max(position) FROM sweep_jobs WHERE sweep = 'rec'"), n - 1);
  EXPECT_EQ(QueryInt(db_, "SELECT count(*) FROM jobs WHERE state = 'pending'"), n);
  EXPECT_EQ(QueryInt(db_, "SELECT pending FROM sweep_counts WHERE sweep = 'rec'"), n);
  // The seeds in membership order are the spec's: 0 … 29 999 for each cell in turn.
  EXPECT_EQ(QueryInt(db_,
                     "SELECT count(*) FROM sweep_jobs AS sj JOIN jobs AS j ON j.id = "
                     "sj.job_id WHERE sj.sweep = 'rec' AND j.seed <> sj.position % 30000"),
            0);
}

}  // namespace
}  // namespace dpw::testing
