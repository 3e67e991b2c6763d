// dpw-worker render and run-one --task room3d as a user runs them: real processes, real
// files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/subprocess.h"

namespace dpw {
namespace {

namespace fs = std::filesystem;
using testing::ProcessResult;
using testing::RunProcess;

// Runs dpw-worker with `args`. Under the sanitizers without LeakSanitizer: its tracer
// crashed stopping a render process's threads at exit ("Tracer caught signal 11", 2 of 2
// runs of ZeroEpisodes… in one clang build, once under GCC); leaks of in-process
// rendering are still checked by room3d_renderer_test and room3d_media_test.
ProcessResult Worker(std::vector<std::string> args) {
  args.insert(args.begin(), DPW_WORKER_BIN);
  return RunProcess(args, {{"ASAN_OPTIONS", "detect_leaks=0"}});
}

std::string Head(const fs::path& p, size_t n) {
  std::ifstream in(p, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<size_t>(in.gcount()));
  return s;
}

class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dpw_render_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(RenderTest, WritesAVideoAndAFilmStrip) {
  const std::string out = (dir_ / "ep").string();
  const auto r = Worker({"render", "--task", "room3d", "--lambda", "0.5", "--seed", "2",
                         "--episodes", "20", "--out", out, "--max-steps", "30"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("after 20 episodes"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("wrote " + out + ".avi"), std::string::npos) << r.err;
  const std::string avi = Head(out + ".avi", 12), png = Head(out + ".png", 8);
  EXPECT_EQ(avi.substr(0, 4), "RIFF");
  EXPECT_EQ(avi.substr(8, 4), "AVI ");
  EXPECT_EQ(png, "\x89PNG\r\n\x1a\n");
}

TEST_F(RenderTest, ZeroEpisodesRendersAnUntrainedRobot) {
  const std::string out = (dir_ / "none").string();
  const auto r = Worker({"render", "--task", "room3d", "--seed", "1", "--episodes", "0", "--out",
                         out, "--max-steps", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("after 0 episodes"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out + ".png"));
}

TEST_F(RenderTest, BadInputIsAOneLineError) {
  auto r = Worker({"render", "--task", "treasure_hunt", "--seed", "1", "--episodes", "1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: --task: render draws the room3d task only"), std::string::npos)
      << r.err;
  r = Worker({"render", "--task", "room3d", "--seed", "1", "--episodes", "-1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--episodes: must be >= 0"), std::string::npos) << r.err;
  r = Worker(
      {"render", "--task", "room3d", "--seed", "1", "--episodes", "0", "--wall-height", "1.2"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--eye-height, --wall-height"), std::string::npos) << r.err;
  r = Worker({"render", "--task", "room3d", "--seed", "1", "--episodes", "0", "--out",
              (dir_ / "missing" / "x").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("error: cannot write video"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "missing"));
}

TEST_F(RenderTest, RunOneRoom3dPrintsACurveWithTestReturns) {
  const auto r = Worker({"run-one", "--task", "room3d", "--lambda", "0.5", "--seed", "1",
                         "--episodes", "50", "--eval-every", "10"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(r.out);
  std::string line;
  int rows = 0, with_test = 0;
  std::getline(in, line);
  EXPECT_EQ(line, "episode,train_return,test_return,steps,n_states,n_actions");
  while (std::getline(in, line)) {
    ++rows;
    const size_t a = line.find(','), b = line.find(',', a + 1), c = line.find(',', b + 1);
    with_test += c > b + 1;
  }
  EXPECT_EQ(rows, 50);
  EXPECT_EQ(with_test, 5);
}

}  // namespace
}  // namespace dpw
