// The room3d module (worker/room3d/room3d_module.h) in this process: a Treasure Hunt job never
// maps the renderer; the first room3d job loads the module (once, also when two threads
// start room3d jobs at once) and its curve is the one the in-process runner gave before
// the renderer moved into the module.
#include "worker/room3d/room3d_module.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "envs/room3d/room3d_config.h"
#include "envs/treasure_hunt/treasure_hunt.h"
#include "worker/job/job_runner.h"

namespace dpw {
namespace {

// Returns this process's memory map (/proc/self/maps).
std::string Maps() {
  std::ifstream in("/proc/self/maps");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Returns how many distinct files whose name contains `name` are mapped.
int MappedFiles(const std::string& maps, const std::string& name) {
  std::vector<std::string> seen;
  std::istringstream in(maps);
  for (std::string line; std::getline(in, line);) {
    const size_t slash = line.find('/');
    if (slash == std::string::npos) continue;
    const std::string path = line.substr(slash);
    if (path.find(name) == std::string::npos) continue;
    bool known = false;
    for (const auto& p : seen) known = known || p == path;
    if (!known) seen.push_back(path);
  }
  return static_cast<int>(seen.size());
}

uint64_t Digest(const Job& job) {
  auto s = RunJob(job, [](const EpisodeStats&) {});
  EXPECT_TRUE(s.ok()) << s.status().message();
  return s.ok() ? s->digest : 0;
}

// The job of room3d_env_test's AWholeJobTwiceIsBitIdentical; its digest was recorded from
// the build that ran room3d in-process (before the module), with run-one:
//   dpw-worker run-one --task room3d --seed 11 --episodes 12 --lambda 0.5
//     --eval-every 4 --eval-episodes 3   →   digest 35997044db292d49
Job KnownRoom3dJob() {
  auto job =
      MakeJob(Room3dSchema(),
              {{"lambda", 0.5}, {"eval_every", int64_t{4}}, {"eval_episodes", int64_t{3}}}, 11, 12);
  EXPECT_TRUE(job.ok()) << job.status().message();
  return *job;
}
constexpr uint64_t kKnownRoom3dDigest = 0x35997044db292d49ull;

// One process per test (ctest runs each test alone), so the order inside a test is the
// order of the process's life.
TEST(Room3dModule, TreasureHuntNeverMapsTheRendererAndTheFirstRoom3dJobLoadsIt) {
  EXPECT_EQ(MappedFiles(Maps(), "libOSMesa"), 0) << "linked at start";
  EXPECT_EQ(MappedFiles(Maps(), "libopencv"), 0) << "linked at start";
  auto th = MakeJob(TreasureHuntSchema(), {{"lambda", 0.5}}, 1, 300);
  ASSERT_TRUE(th.ok());
  EXPECT_EQ(Digest(*th), 0x52707c4efb53560dull);  // run-one's, before the module too
  std::string maps = Maps();
  EXPECT_EQ(MappedFiles(maps, "libOSMesa"), 0);
  EXPECT_EQ(MappedFiles(maps, "libopencv"), 0);
  EXPECT_EQ(MappedFiles(maps, "libdpw_room3d_runner.so"), 0);
  EXPECT_FALSE(Room3dModuleLoaded());

  EXPECT_EQ(Digest(KnownRoom3dJob()), kKnownRoom3dDigest);
  EXPECT_TRUE(Room3dModuleLoaded());
  maps = Maps();
  EXPECT_EQ(MappedFiles(maps, "libdpw_room3d_runner.so"), 1);
  EXPECT_EQ(MappedFiles(maps, "libOSMesa"), 1);
  EXPECT_GE(MappedFiles(maps, "libopencv_core"), 1);
  EXPECT_NE(LoadRoom3dModule().path.find("libdpw_room3d_runner.so"), std::string::npos);
}

TEST(Room3dModule, TwoThreadsStartingRoom3dJobsAtOnceLoadItOnce) {
  const Job job = KnownRoom3dJob();
  uint64_t d[2] = {0, 0};
  std::thread a([&] { d[0] = Digest(job); });
  std::thread b([&] { d[1] = Digest(job); });
  a.join();
  b.join();
  EXPECT_EQ(d[0], kKnownRoom3dDigest);
  EXPECT_EQ(d[1], kKnownRoom3dDigest);
  EXPECT_EQ(MappedFiles(Maps(), "libdpw_room3d_runner.so"), 1);
}

TEST(Room3dModule, ARoom3dCheckpointResumesThroughTheModule) {
  const Job job = KnownRoom3dJob();
  std::vector<std::vector<uint8_t>> records;
  RunJobOptions opt;
  opt.policy = CheckpointPolicy{5, 0.0};
  opt.on_checkpoint = [&](std::vector<uint8_t> r, int64_t) { records.push_back(std::move(r)); };
  auto whole = RunJob(
      job, [](const EpisodeStats&) {}, opt);
  ASSERT_TRUE(whole.ok()) << whole.status().message();
  EXPECT_EQ(whole->digest, kKnownRoom3dDigest);
  ASSERT_EQ(records.size(), 2u);  // at episodes 5 and 10
  auto c = DecodeCheckpoint(records[1], job);
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->next_episode, 10);
  RunJobOptions resume;
  resume.resume = &*c;
  int64_t rows = 0;
  auto rest = RunJob(
      job, [&](const EpisodeStats&) { ++rows; }, resume);
  ASSERT_TRUE(rest.ok()) << rest.status().message();
  EXPECT_EQ(rows, 2);
  EXPECT_EQ(rest->digest, kKnownRoom3dDigest);
}

TEST(Room3dModule, AnErrorInsideTheModuleIsTheJobsError) {
  const Job job = KnownRoom3dJob();
  // A resume record of another job: refused inside the module, before any row.
  Checkpoint other;
  other.task = "treasure_hunt";
  RunJobOptions opt;
  opt.resume = &other;
  int64_t rows = 0;
  auto s = RunJob(
      job, [&](const EpisodeStats&) { ++rows; }, opt);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("not of this job"), std::string::npos)
      << s.status().message();
  EXPECT_EQ(rows, 0);
}

}  // namespace
}  // namespace dpw
