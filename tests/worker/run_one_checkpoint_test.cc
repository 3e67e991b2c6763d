// dpw-worker run-one with --checkpoint / --resume-from as a user runs it: real processes
// killed with SIGKILL or interrupted with SIGINT, then resumed; the joined curve is the
// uninterrupted run's, bit for bit (the CSV prints every double exactly, shortest form).
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/subprocess.h"

namespace dpw {
namespace {

using testing::ChildProcess;
using testing::ProcessResult;
using testing::RunProcess;

std::vector<std::string> Lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// A temporary directory, removed with its files on destruction.
class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/dpw-ckpt-XXXXXX";
    path_ = mkdtemp(tmpl);
  }
  ~TempDir() { std::system(("rm -rf '" + path_ + "'").c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

bool Exists(const std::string& path) { return access(path.c_str(), F_OK) == 0; }

// Waits until `dir`/`name` exists (it appears by rename), with a deadline: inotify events,
// no sleeping. Returns whether it exists.
bool WaitForFile(const std::string& dir, const std::string& name,
                 std::chrono::milliseconds timeout) {
  const int fd = inotify_init1(IN_CLOEXEC | IN_NONBLOCK);
  if (fd < 0) return false;
  inotify_add_watch(fd, dir.c_str(), IN_MOVED_TO | IN_CREATE | IN_CLOSE_WRITE);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool found = Exists(dir + "/" + name);  // checked after the watch: no event is missed
  while (!found) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left.count())) > 0) {
      char buf[4096];
      while (read(fd, buf, sizeof buf) > 0) {
      }
    }
    found = Exists(dir + "/" + name);
  }
  close(fd);
  return found;
}

const std::vector<std::string> kJob = {
    DPW_WORKER_BIN, "run-one", "--task", "treasure_hunt", "--variant", "hole_noise", "--lambda",
    "0.5",          "--init",  "5",      "--seed",        "4",         "--episodes", "100000",
    "--eval-every", "997",     "-q"};

std::vector<std::string> With(std::vector<std::string> extra) {
  std::vector<std::string> a = kJob;
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// Returns the episode of a CSV row (its first field).
long long EpisodeOf(const std::string& row) { return std::atoll(row.c_str()); }

// Interrupts a checkpointing run-one with `sig` once its first checkpoint exists, resumes
// it and checks the joined curve against the uninterrupted run. Returns the checkpoint's
// episode.
long long InterruptAndResume(int sig, int expected_exit) {
  TempDir dir;
  const std::string ck = dir.path() + "/job.ckpt";
  ChildProcess first(With({"--checkpoint", ck, "--checkpoint-every-episodes", "300"}));
  EXPECT_TRUE(WaitForFile(dir.path(), "job.ckpt", std::chrono::seconds(120)));
  first.Signal(sig);
  const ProcessResult r1 = first.Wait(std::chrono::seconds(120));
  EXPECT_EQ(r1.exit_code, expected_exit) << r1.err;
  const ProcessResult resumed = RunProcess(With({"--resume-from", ck}));
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  const ProcessResult full = RunProcess(kJob);
  EXPECT_EQ(full.exit_code, 0) << full.err;

  const auto a = Lines(r1.out), b = Lines(resumed.out), want = Lines(full.out);
  EXPECT_EQ(want.size(), 100001u);
  if (b.size() < 2 || a.empty()) {
    ADD_FAILURE() << "no output";
    return -1;
  }
  const long long k = EpisodeOf(b[1]);
  EXPECT_GT(k, 0);
  EXPECT_EQ(b.size(), 100001u - static_cast<size_t>(k));
  std::vector<std::string> joined = {a[0]};
  for (size_t i = 1; i < a.size() && static_cast<long long>(i) <= k; ++i) joined.push_back(a[i]);
  EXPECT_EQ(joined.size(), static_cast<size_t>(k) + 1) << "rows before the checkpoint missing";
  joined.insert(joined.end(), b.begin() + 1, b.end());
  EXPECT_EQ(joined.size(), want.size());
  size_t diffs = 0;
  for (size_t i = 0; i < std::min(joined.size(), want.size()); ++i) diffs += joined[i] != want[i];
  EXPECT_EQ(diffs, 0u);
  if (sig == SIGINT) {
    // Stopped at a boundary: the first run printed exactly the rows before the final
    // checkpoint (and said where it stopped).
    EXPECT_EQ(a.size(), static_cast<size_t>(k) + 1);
    EXPECT_NE(r1.err.find("interrupted by signal 2 before episode " + std::to_string(k)),
              std::string::npos)
        << r1.err;
  }
  return k;
}

TEST(RunOneCheckpoint, SigkillThenResumeFromTheLastPeriodicCheckpoint) {
  const long long k = InterruptAndResume(SIGKILL, 128 + SIGKILL);
  EXPECT_EQ(k % 300, 0);  // a periodic checkpoint
}

TEST(RunOneCheckpoint, SigintWritesAFinalCheckpointAtTheStopBoundary) {
  InterruptAndResume(SIGINT, 128 + SIGINT);
}

TEST(RunOneCheckpoint, ResumeDigestEqualsTheUninterruptedRun) {
  TempDir dir;
  const std::string ck = dir.path() + "/c";
  const std::vector<std::string> job = {DPW_WORKER_BIN, "run-one", "--task", "treasure_hunt",
                                        "--lambda",     "0.5",     "--seed", "3",
                                        "--episodes",   "400"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = job;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  // A whole run with a checkpoint every 150 episodes leaves the one at 300.
  const ProcessResult r1 =
      RunProcess(with({"--checkpoint", ck, "--checkpoint-every-episodes", "150"}));
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  const ProcessResult r2 = RunProcess(with({"--resume-from", ck, "--format", "json"}));
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_NE(r2.err.find("400 episodes (resumed at 300)"), std::string::npos) << r2.err;
  EXPECT_NE(r2.out.find("\"first_episode\": 300"), std::string::npos);
  const auto digest = [](const std::string& err) { return err.substr(err.rfind("digest ")); };
  EXPECT_EQ(digest(r1.err), digest(r2.err));
}

TEST(RunOneCheckpoint, BadCheckpointOptionsGiveOneLineErrors) {
  TempDir dir;
  const std::string ck = dir.path() + "/c";
  const std::vector<std::string> job = {DPW_WORKER_BIN, "run-one", "--task", "treasure_hunt",
                                        "--lambda",     "0.5",     "--seed", "3",
                                        "--episodes",   "50"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = job;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  ASSERT_EQ(RunProcess(with({"--checkpoint", ck, "--checkpoint-every-episodes", "20"})).exit_code,
            0);
  struct Case {
    std::vector<std::string> args;
    std::string names;
  };
  const std::vector<Case> cases = {
      {{"--resume-from", dir.path() + "/missing"}, "--resume-from"},
      {{"--checkpoint-every-episodes", "5"}, "--checkpoint"},
      {{"--checkpoint", ck, "--checkpoint-every-seconds", "-1"}, "--checkpoint-every-seconds"},
  };
  for (const auto& c : cases) {
    const ProcessResult r = RunProcess(with(c.args));
    EXPECT_EQ(r.exit_code, 2) << c.names;
    EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << r.err;
  }
  // Another job's checkpoint (another seed): refused, naming the file and both job ids.
  std::vector<std::string> other = with({"--resume-from", ck});
  other[7] = "4";
  ProcessResult r = RunProcess(other);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("not of this job"), std::string::npos) << r.err;
  // A file that is no checkpoint.
  const std::string junk = dir.path() + "/junk";
  std::system(("echo hello > '" + junk + "'").c_str());
  r = RunProcess(with({"--resume-from", junk}));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not a checkpoint record"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace dpw
