// ExecutableDir: the folder of the running test binary.
#include "common/self_path.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

namespace dpw {
namespace {

TEST(ExecutableDir, IsTheFolderHoldingThisTestBinary) {
  const std::string dir = ExecutableDir();
  ASSERT_FALSE(dir.empty());
  EXPECT_NE(dir.back(), '/');
  EXPECT_TRUE(std::filesystem::is_directory(dir));
  EXPECT_EQ(access((dir + "/self_path_test").c_str(), X_OK), 0) << dir;
  EXPECT_EQ(std::filesystem::path(dir).filename(), "common");
}

}  // namespace
}  // namespace dpw
