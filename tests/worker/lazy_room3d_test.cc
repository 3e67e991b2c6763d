// dpw-worker as a user starts it: --version, run-one of a Treasure Hunt job and an idle
// worker never map the renderer (OSMesa, OpenCV); run-one and render of a room3d job load
// the room3d module, found beside the binary's ../lib as after `cmake --install`; a
// missing module is an error naming the path for room3d jobs only.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/subprocess.h"

namespace dpw {
namespace {

namespace fs = std::filesystem;
using testing::ChildProcess;
using testing::ProcessResult;
using testing::RunProcess;

// The dynamic loader reports every object it maps (DT_NEEDED and dlopen) on stderr.
const std::map<std::string, std::string> kLoaderTrace = {{"LD_DEBUG", "files"}};

const std::vector<std::string> kTreasure = {"run-one", "--task", "treasure_hunt", "--lambda", "0.5",
                                            "--seed",  "1",      "--episodes",    "300",      "-q"};
const std::vector<std::string> kRoom3d = {"run-one", "--task", "room3d",     "--lambda", "0.5",
                                          "--seed",  "1",      "--episodes", "2",        "-q"};

ProcessResult Worker(std::vector<std::string> args,
                     const std::map<std::string, std::string>& env = {},
                     const std::string& bin = DPW_WORKER_BIN) {
  args.insert(args.begin(), bin);
  return RunProcess(args, env);
}

bool Has(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

TEST(LazyRoom3d, VersionAndTreasureHuntRunOneNeverLoadTheRenderer) {
  for (const auto& args : {std::vector<std::string>{"--version"}, kTreasure}) {
    const ProcessResult r = Worker(args, kLoaderTrace);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ASSERT_TRUE(Has(r.err, "file=libddsc")) << "no loader trace: " << r.err.substr(0, 2000);
    EXPECT_FALSE(Has(r.err, "libOSMesa")) << args[0];
    EXPECT_FALSE(Has(r.err, "libopencv")) << args[0];
    EXPECT_FALSE(Has(r.err, "libLLVM")) << args[0];
    EXPECT_FALSE(Has(r.err, "libdpw_room3d_runner.so")) << args[0];
  }
}

TEST(LazyRoom3d, ARoom3dRunOneLoadsTheModuleAndTheRenderer) {
  const ProcessResult r = Worker(kRoom3d, kLoaderTrace);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Has(r.err, "libdpw_room3d_runner.so [0];  dynamically loaded")) << r.err;
  EXPECT_TRUE(Has(r.err, "libOSMesa"));
  EXPECT_TRUE(Has(r.err, "libopencv_core"));
}

TEST(LazyRoom3d, AnIdleWorkerNeverMapsTheRenderer) {
  const int domain = 1 + static_cast<int>(::getpid() % 200);
  // A service of its own too: no coordinator of a concurrent test takes it for a worker.
  ChildProcess w({DPW_WORKER_BIN, "--loopback", "--domain", std::to_string(domain), "--service",
                  "lazy-room3d-test-" + std::to_string(::getpid())});
  ASSERT_TRUE(w.WaitForStderr("serving", std::chrono::seconds(30)));
  std::ifstream in("/proc/" + std::to_string(w.pid()) + "/maps");
  std::stringstream maps;
  maps << in.rdbuf();
  ASSERT_TRUE(Has(maps.str(), "libddsc")) << maps.str();
  EXPECT_FALSE(Has(maps.str(), "libOSMesa"));
  EXPECT_FALSE(Has(maps.str(), "libopencv"));
  EXPECT_FALSE(Has(maps.str(), "libdpw_room3d_runner.so"));
  w.Signal(SIGTERM);
  const ProcessResult r = w.Wait(std::chrono::seconds(30));
  EXPECT_FALSE(r.timed_out);
}

TEST(LazyRoom3d, AMissingModuleFailsRoom3dJobsOnlyNamingThePath) {
  const std::string path = "/nonexistent/dpw/libdpw_room3d_runner.so";
  const std::map<std::string, std::string> env = {{"DPW_ROOM3D_MODULE", path}};
  ProcessResult r = Worker(kRoom3d, env);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Has(r.err, "error: room3d: cannot load the room3d module")) << r.err;
  EXPECT_TRUE(Has(r.err, path)) << r.err;
  r = Worker({"render", "--task", "room3d", "--seed", "1", "--episodes", "0", "--out",
              "/nonexistent/dpw/out"},
             env);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(Has(r.err, path)) << r.err;
  r = Worker(kTreasure, env);
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// The installed layout: PREFIX/bin/dpw-worker finds PREFIX/lib/libdpw_room3d_runner.so.
TEST(LazyRoom3d, TheModuleIsFoundInLibBesideBin) {
  const fs::path prefix = fs::temp_directory_path() / ("dpw_lazy_" + std::to_string(::getpid()));
  fs::create_directories(prefix / "bin");
  fs::create_directories(prefix / "lib");
  fs::copy_file(DPW_WORKER_BIN, prefix / "bin" / "dpw-worker");
  fs::copy_file(DPW_ROOM3D_MODULE_FILE, prefix / "lib" / "libdpw_room3d_runner.so");
  const ProcessResult r = Worker(kRoom3d, kLoaderTrace, (prefix / "bin" / "dpw-worker").string());
  fs::remove_all(prefix);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Has(r.err, "file=" + (prefix / "bin" / ".." / "lib").string() +
                             "/libdpw_room3d_runner.so [0];  dynamically loaded"))
      << r.err;
}

}  // namespace
}  // namespace dpw
