// The results store under load: concurrent readers, a writer killed mid-transaction and
// the ingest rate of the hot path.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

#include "coordinator/store/results_writer.h"
#include "tests/coordinator/store_test_util.h"

namespace dpw {
namespace {

using store_test::Ep;
using store_test::MakeNewJob;
using store_test::MakeSweep;
using store_test::OpenOrDie;
using store_test::OpenReaderOrDie;
using store_test::RawDb;
using store_test::TempDir;

TEST(StoreConcurrency, ReadersNeverFailWhileTheWriterCommits) {
  TempDir dir;
  const std::string path = dir.File("r.db");
  constexpr int kJobs = 200, kEpisodes = 1000;  // 200 000 rows
  auto writer = OpenOrDie(path);
  ASSERT_NE(writer, nullptr);
  std::vector<NewJob> jobs;
  for (int j = 0; j < kJobs; ++j)
    jobs.push_back(MakeNewJob({{"lambda", j % 2 ? 0.5 : 0.0}}, j / 2, kEpisodes));
  ASSERT_TRUE(writer->PutSweep(MakeSweep("s", kJobs)).ok());
  ASSERT_TRUE(writer->AddSweepJobs("s", jobs).ok());
  auto reader = OpenReaderOrDie(path);
  ASSERT_NE(reader, nullptr);

  std::atomic<bool> writing{true};
  std::string writer_error;
  std::thread w([&] {
    std::vector<EpisodeStats> batch;
    for (int j = 0; j < kJobs && writer_error.empty(); ++j) {
      Status st = writer->JobAssigned(jobs[j].id, 1, "w");
      for (int e0 = 0; st.ok() && e0 < kEpisodes; e0 += 100) {
        batch.clear();
        for (int e = e0; e < e0 + 100; ++e) batch.push_back(Ep(e, j + e * 1e-3));
        st = writer->AppendCurve(jobs[j].id, batch.data(), batch.size());
      }
      if (st.ok()) st = writer->JobDone(jobs[j].id, 1, 0.01);
      if (st.ok()) st = writer->Flush();  // every 1 000 rows
      if (!st.ok()) writer_error = st.message();
    }
    writing = false;
  });

  std::vector<std::string> errors;
  int64_t reads = 0, last_stored = 0, last_done = 0;
  bool monotone = true;
  auto read_once = [&] {
    auto p = reader->Progress("s");
    if (!p.ok()) {
      errors.push_back(p.status().message());
      return;
    }
    if (p->episodes_stored < last_stored || p->done < last_done) monotone = false;
    last_stored = p->episodes_stored;
    last_done = p->done;
    auto cells = reader->CellResults("s");
    if (!cells.ok()) errors.push_back(cells.status().message());
    ++reads;
  };
  while (writing && errors.size() < 5) read_once();
  w.join();
  read_once();
  EXPECT_TRUE(writer_error.empty()) << writer_error;
  EXPECT_TRUE(errors.empty()) << errors.front();
  EXPECT_TRUE(monotone);
  EXPECT_GE(reads, 2);
  EXPECT_EQ(last_done, kJobs);
  EXPECT_EQ(last_stored, int64_t{kJobs} * kEpisodes);
  auto cells = reader->CellResults("s");
  ASSERT_TRUE(cells.ok());
  ASSERT_EQ(cells->size(), 2u);
  EXPECT_EQ((*cells)[0].seeds_done, kJobs / 2);
  RecordProperty("reader_iterations", static_cast<int>(reads));
  std::printf("reader iterations while writing: %lld\n", static_cast<long long>(reads));
}

// --- kill -9 in the middle of a transaction ---

// Writes all of `line` to `fd`; false on failure.
bool WriteAll(int fd, const std::string& line) {
  size_t off = 0;
  while (off < line.size()) {
    const ssize_t n = write(fd, line.data() + off, line.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    off += static_cast<size_t>(n);
  }
  return true;
}

// The child: commits batches of kBatch rows, reporting "C <rows committed>" after each
// Flush. Between batches it opens the next transaction with a first half batch, reports
// "T" and waits for a command byte: 'c' completes and commits the batch, 'k' appends a
// large uncommitted chunk (spilling into the WAL), reports "K" and waits to be killed.
[[noreturn]] void CrashChild(const std::string& path, const NewJob& job, int report_fd,
                             int command_fd) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  constexpr int kHalf = 500, kChunk = 60000;
  auto fail = [&](const std::string& why) {
    WriteAll(report_fd, "E " + why + "\n");
    _exit(1);
  };
  auto opened = ResultsWriter::Open(path);
  if (!opened.ok()) fail(opened.status().message());
  auto store = std::move(opened).value();
  Status st = store->PutSweep(MakeSweep("crash", 1));
  if (st.ok()) st = store->AddSweepJobs("crash", {job});
  if (st.ok()) st = store->JobAssigned(job.id, 1, "child");
  if (st.ok()) st = store->Flush();
  if (!st.ok()) fail(st.message());
  int64_t next = 0, committed = 0;
  std::vector<EpisodeStats> rows;
  auto append = [&](int n) {
    rows.clear();
    for (int i = 0; i < n; ++i, ++next) rows.push_back(Ep(next, static_cast<double>(next)));
    for (size_t i = 0; i < rows.size(); i += 100) {
      const Status s =
          store->AppendCurve(job.id, rows.data() + i, std::min<size_t>(100, rows.size() - i));
      if (!s.ok()) fail(s.message());
    }
  };
  for (;;) {
    append(kHalf);
    if (!WriteAll(report_fd, "T\n")) _exit(2);
    char cmd = 0;
    if (read(command_fd, &cmd, 1) != 1) _exit(3);
    if (cmd == 'k') {
      append(kChunk);
      WriteAll(report_fd, "K\n");
      for (;;) pause();
    }
    append(kHalf);
    st = store->Flush();
    if (!st.ok()) fail(st.message());
    committed = next;
    if (!WriteAll(report_fd, "C " + std::to_string(committed) + "\n")) _exit(2);
  }
}

// Reads one line from `fd` before `deadline`; empty on timeout, EOF or error.
std::string ReadLine(int fd, std::chrono::steady_clock::time_point deadline, std::string* buf) {
  for (;;) {
    const size_t nl = buf->find('\n');
    if (nl != std::string::npos) {
      std::string line = buf->substr(0, nl);
      buf->erase(0, nl + 1);
      return line;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return "";
    pollfd p{fd, POLLIN, 0};
    const int r = poll(&p, 1, static_cast<int>(left.count()));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return "";
    char chunk[256];
    const ssize_t n = read(fd, chunk, sizeof chunk);
    if (n <= 0) return "";
    buf->append(chunk, static_cast<size_t>(n));
  }
}

TEST(StoreCrash, KillMinus9MidTransactionLosesOnlyTheOpenBatch) {
  TempDir dir;
  const std::string path = dir.File("crash.db");
  const NewJob job = MakeNewJob({{"lambda", 0.5}}, 0, kMaxEpisodes);
  int report[2], command[2];
  ASSERT_EQ(pipe(report), 0);
  ASSERT_EQ(pipe(command), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    close(report[0]);
    close(command[1]);
    CrashChild(path, job, report[1], command[0]);
  }
  close(report[1]);
  close(command[0]);

  constexpr int kCommitsBeforeKill = 20;
  std::vector<int64_t> commits;
  std::string buf, failure;
  bool killed = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!killed && failure.empty()) {
    const std::string line = ReadLine(report[0], deadline, &buf);
    if (line.empty()) {
      failure = "no report from the child before the deadline";
    } else if (line == "T") {
      const char cmd = commits.size() >= kCommitsBeforeKill ? 'k' : 'c';
      if (!WriteAll(command[1], std::string(1, cmd))) failure = "command pipe broken";
    } else if (line == "K") {
      // The child is blocked inside its transaction with uncommitted rows.
      ASSERT_EQ(kill(pid, SIGKILL), 0);
      killed = true;
    } else if (line[0] == 'C') {
      commits.push_back(std::stoll(line.substr(2)));
    } else {
      failure = "child: " + line;
    }
  }
  if (!killed) kill(pid, SIGKILL);
  int wstatus = 0;
  ASSERT_EQ(waitpid(pid, &wstatus, 0), pid);
  close(report[0]);
  close(command[1]);
  ASSERT_TRUE(failure.empty()) << failure;
  ASSERT_TRUE(WIFSIGNALED(wstatus) && WTERMSIG(wstatus) == SIGKILL);
  ASSERT_GE(commits.size(), static_cast<size_t>(kCommitsBeforeKill));
  const int64_t last = commits.back();
  {
    RawDb db(path);
    EXPECT_EQ(db.One("PRAGMA integrity_check").text, "ok");
    auto r = db.Query(
        "SELECT count(*), min(episode), max(episode), sum(train_return = episode) "
        "FROM curve");
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(static_cast<int64_t>(r[0][0].num), last) << "rows present vs last commit";
    EXPECT_EQ(static_cast<int64_t>(r[0][1].num), 0);
    EXPECT_EQ(static_cast<int64_t>(r[0][2].num), last - 1);
    EXPECT_EQ(static_cast<int64_t>(r[0][3].num), last);
    EXPECT_EQ(db.One("SELECT state FROM jobs").text, "running");
  }
  // The store reopens for writing and carries on.
  auto store = OpenOrDie(path);
  ASSERT_NE(store, nullptr);
  auto p = store->Progress("crash");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->episodes_stored, last);
  EXPECT_EQ(p->running, 1);
  const EpisodeStats next = Ep(last, 1.0);
  EXPECT_TRUE(store->AppendCurve(job.id, &next, 1).ok());
  EXPECT_TRUE(store->Flush().ok());
}

// --- ingest rate ---

TEST(StoreBench, AppendCurveRowsPerSecond) {
  TempDir dir;
  const std::string path = dir.File("bench.db");
  auto store = OpenOrDie(path);
  ASSERT_NE(store, nullptr);
  constexpr int kJobs = 20, kEpisodes = 50000;  // 1 000 000 rows
  std::vector<NewJob> jobs;
  for (int j = 0; j < kJobs; ++j) jobs.push_back(MakeNewJob({{"lambda", 0.5}}, j, kEpisodes));
  ASSERT_TRUE(store->PutSweep(MakeSweep("bench", kJobs)).ok());
  ASSERT_TRUE(store->AddSweepJobs("bench", jobs).ok());
  for (const auto& j : jobs) ASSERT_TRUE(store->JobAssigned(j.id, 1, "w").ok());
  ASSERT_TRUE(store->Flush().ok());
  // Interleaved like a coordinator receiving batches of ~100 rows from many jobs.
  std::vector<std::vector<EpisodeStats>> batches(kJobs);
  const auto t0 = std::chrono::steady_clock::now();
  for (int e0 = 0; e0 < kEpisodes; e0 += 100) {
    for (int j = 0; j < kJobs; ++j) {
      auto& b = batches[j];
      b.clear();
      for (int e = e0; e < e0 + 100; ++e)
        b.push_back(Ep(e, -0.5 * e, e % 10 == 0 ? 1.0 * e : NAN, e / 7));
      ASSERT_TRUE(store->AppendCurve(jobs[j].id, b.data(), b.size()).ok());
      ASSERT_TRUE(store->MaybeFlush().ok());
    }
  }
  ASSERT_TRUE(store->Flush().ok());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double rate = kJobs * static_cast<double>(kEpisodes) / s;
  RecordProperty("append_curve_rows_per_s", static_cast<int>(rate));
  std::printf("AppendCurve: %d rows in %.3f s = %.0f rows/s\n", kJobs * kEpisodes, s, rate);
  RawDb db(path);
  EXPECT_EQ(db.One("SELECT count(*) FROM curve").num, kJobs * static_cast<double>(kEpisodes));
}

}  // namespace
}  // namespace dpw
