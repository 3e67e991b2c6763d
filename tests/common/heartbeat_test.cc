#include "common/heartbeat.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>

namespace dpw {
namespace {

// Returns the file's mtime in seconds (-1 if it does not exist).
time_t MTime(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0 ? st.st_mtime : -1;
}

// Sets the file's mtime to `t`.
void SetMTime(const std::string& path, time_t t) {
  struct timespec ts[2] = {{t, 0}, {t, 0}};
  ASSERT_EQ(utimensat(AT_FDCWD, path.c_str(), ts, 0), 0);
}

class HeartbeatTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/dpw-hb-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    path_ = dir_ + "/beat";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_, path_;
};

TEST_F(HeartbeatTest, FirstBeatCreatesTheFileAndLaterBeatsRefreshIt) {
  Heartbeat hb(path_, std::chrono::milliseconds(0));
  ASSERT_TRUE(hb.Beat().ok());
  ASSERT_GE(MTime(path_), 0);
  SetMTime(path_, 1000);  // as if the last beat were long ago
  ASSERT_TRUE(hb.Beat().ok());
  EXPECT_GE(MTime(path_), std::time(nullptr) - 5);
}

TEST_F(HeartbeatTest, BeatsWithinTheIntervalDoNotTouchTheFile) {
  Heartbeat hb(path_, std::chrono::hours(1));
  ASSERT_TRUE(hb.Beat().ok());
  SetMTime(path_, 1000);
  ASSERT_TRUE(hb.Beat().ok());
  EXPECT_EQ(MTime(path_), 1000);
}

TEST_F(HeartbeatTest, EmptyPathIsANoOpAndAnUnwritablePathIsAnIoError) {
  Heartbeat none("");
  EXPECT_TRUE(none.Beat().ok());
  Heartbeat bad(dir_ + "/no/such/dir/beat");
  const Status s = bad.Beat();
  EXPECT_EQ(s.code(), Status::Code::kIoError);
  EXPECT_NE(s.message().find("heartbeat"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace dpw
